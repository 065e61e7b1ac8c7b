# The stereo AR system of Ng, Tan, Wong (../shared/seeds/000_..., Sec. III): a 5 cm cube and
# 10 cm axes registered on the palm by the 6DOF hand pose.
#   camera (synthetic_stereo, writes its true rig to <out>/stereo_rig.yml at open(), before the
#   other nodes open) -> per view: stereo_rectify -> skin_mask (eq. (1)) -> hand_contour ->
#   hand_features; both views -> stereo_triangulate (eq. (2)) -> points_filter -> hand_pose
#   (steps 1-7, eq. (3)) -> ar_render -> video + pose JSONL.
# Calibration: the nodes' `calibration: stereo_rig.yml` is looked up first under the run's output
# folder (where camera.calibration_out put it), then as given. With a real rig calibrated by
# graphs/calibrate_stereo.yaml, set the three calibration params to
# out/calibrate_stereo/stereo_calib.yml and swap the camera for video sources.
# Skin parameters: eq. (1)'s Cb >= 77 also takes the synthetic room's wooden desk, door and shelf
# (Cb ~105-110, the hand ~118-126), which join the forearm into one blob, so cb_min is 108 here;
# the opening (11 px) cuts the thin skin-coloured book spines off the fingers (9 px leaves them:
# detection 0.24), and the closing is small (5 px): a wider one (9) bridges the finger gaps near
# their bases, which lifts the palm's upper edge and pulls the distance-transform maximum towards
# the fingers (left-view palm-centre error, medians over palm_pose: (3.2, -5.8) px with 13/9,
# (2.5, -1.4) px with 11/5). The paper's exact
# ranges: --set skin_left.cb_min=77 --set skin_right.cb_min=77.
# The two views' chains are independent parallel nodes until stereo_triangulate, so they run
# concurrently (and so do successive frames).
# Tracking window: each view's hand_contour.contour@prev feeds the `track` input of that view's
# skin_mask and hand_contour (and of rect_right): they work only in the previous hand's bounding
# box grown by track_margin_px (32: the opening kernel plus the hand's motion between frames; 24
# lost 2.6% of the frames of seed 4's palm_pose, 48 0.6%), the whole view when there was no hand.
# rect_left stays whole (the overlay is drawn on it). On palm_pose (seed 1) the eval is the same
# (detection 0.830 vs 0.832 without); the 1-thread sum of node medians ~0.8x. Off:
# --set X.track_margin_px=-1 for X in rect_right skin_left skin_right contour_left contour_right.
# Fingertips are the finger ends along their axes (hand_features tip: apex; the paper's hull-vertex
# mean: --set features_left.tip=hull_mean --set features_right.tip=hull_mean).
# The palm centre fills the contour's shallow notches (defects up to defect_depth_px deep, i.e.
# all but the finger gaps: hand_features notch_fill_px: 20) before the distance transform: shaded
# skin missed at the palm-wrist junction otherwise pulls the centre towards the fingers (0 = the
# paper's plain transform).
# Disparities are refined by patch correlation (points.refine_px: 6; 0 = the paper's feature
# disparities only), the palm's patch in Cr (points.palm_channel: cr): in grey the skin's specular
# highlights, which move between the views, put the palm 0.44 px of disparity (~1.9 mm) too far
# and tilt the hand by ~1.5 deg about its across axis. Eval on seed 1 (grey -> cr): translation
# 2.96 -> 2.44 mm, rotation 2.66 -> 2.05 deg, cube 3.63 -> 3.79 px (the grey depth error had
# partly cancelled the palm centre's image error in the cube's corners); seed 4: 3.23 -> 2.74 mm,
# 1.80 -> 1.52 deg, 4.86 -> 4.53 px; seed 3: 5.11 -> 4.33 mm, 3.05 -> 2.68 deg, 7.97 -> 7.27 px.
# Adaptive skin (skin_mask adapt: true, 2026-12-20): eq. (1)'s fixed box misses the hand's
# warm-lit highlights (Cb < 108) and much of seed 3's redder skin, and widening it takes in the
# desk. With the previous frame's hand as the sample (CrCb histograms of the hand and of its
# surroundings, a pixel in a loose box is skin where the hand's share wins), the left mask's IoU
# with the true silhouette (every 20th frame) goes 0.87 -> 0.91 on seed 1 and 0.79 -> 0.88 on
# seed 3, and detection on palm_pose 0.83 -> 0.99. On its own it moves the palm centre towards the
# fingers (the knuckles' highlights come back, the shaded palm-wrist corner does not: cube 3.91 ->
# 6.29 px); the centroid of the distance plateau (hand_features plateau_px: 12) takes that out
# again, the left view's own features for the 3D points (points.image_point: left; the right view's
# palm centre carries a +3.3 px parallax bias, see below) and the distal tip axis
# (distal_ratio: 0.9) finish it. Eval, cube px seeds 1 / 3 / 4 (translation mm, rotation deg on
# seed 1): before 3.91 / 6.82 / 2.98 (2.55, 2.02); adapt 6.29 / 6.53 / 4.96; adapt + plateau 12
# 3.49 / 3.66 / 2.26 (2.25, 1.83); + image_point left + distal 0.9 2.68 / 2.58 / 3.00 (1.86,
# 1.70); this graph (the same with adapt's samples taken on a half-resolution grid, for speed)
# 2.66 / 2.75 / 2.87 (1.87, 1.69), palm-middle distance 1.85 mm, detection 0.99, false hands
# 0 / 0. Adapt costs ~0.35-0.55 ms per view on the 2026-12-20 VM. Without adapt, plateau 12 gave
# 3.56 / 3.33 / 3.80 and image_point left + distal 0.9 3.87 / 7.73 / 4.43. Tried on the way and
# dropped: a luma-dependent box (Cb floor 100 for Y >= 150-170: 6.1-6.8 px; Cr floor 130-131 and
# Cb ceiling 127-129 for Y <= 110-120: 3.70-4.29 on seed 1, worse on 3 and 4), chroma normalised
# by luma (7.0 px, seeds 3 and 4 lost), a median or bilateral filter before the threshold
# (4.4-70 px).
# Earlier findings (before adapt), kept for the record:
# Each feature's 3D point from the mean of the two views' features (points.image_point: mean):
# the views' contours are segmented apart and their
# errors partly average out. Eval (left -> mean): cube seed 1 3.79 -> 3.91 px (both views' palm
# centres err the same way there), seed 4 4.53 -> 2.98, seed 3 7.27 -> 6.82; translation seed 1
# 2.44 -> 2.55 mm, seed 4 2.74 -> 1.92; rotation 2.05 -> 2.02, 1.52 -> 1.41 deg. `handflow eval`
# reports seeds 3 and 4 beside the default scene (*_seed3, *_seed4).
# Before adapt, what was left of the cube error was the left view's skin mask: with the true
# silhouette in its place (graphs/ng2014_stereo_ar.true_silhouette.yaml), image_point: left and hand_features
# distal_ratio: 0.9 the cube error is 2.33 / 2.20 / 2.30 px on seeds 1 / 3 / 4. With the skin
# mask the left palm centre lies (+2.5, -1.4) px off (median; (+0.8, -0.9) with the silhouette):
# bright, warm-lit skin below cb_min 108 and shaded skin at the palm-wrist junction are missing,
# the inscribed circle shrinks (3.8 px in radius) and slides along the palm. Growing the mask back
# into the thresholded pixels next to it after the opening (1-8 px) or into the pixels with Cb
# down to 95 also refills the finger gaps, lifting the palm centre 2.5-4 px towards the fingers
# (cube 6-10 px); kept out of the opened mask's convexity defects deeper than 20 px (the finger
# gaps), 4 px of regrowth leaves the palm's height (dy -1.35 px) and puts the middle tip right
# ((-0.26, 0.14) px against (-1.09, 2.16)), but the palm stays 2.2 px off in x and the rotation
# worsens (cube 4.66 / 11.18 / 3.21 px); a least-squares circle through the palm's contour (with image_point: left and
# distal_ratio: 0.9) is a narrow optimum (contour points out to 1.3 palm radii: 3.57 px, 1.15 or
# 1.4: 4.3-4.9) and worse than the distance maximum on the true silhouette (5.5 against 2.3).
# A wider plateau (hand_features plateau_px) trades the biases instead: cube seeds 1 / 3 / 4 with
# 1 3.91 / 6.82 / 2.98 px, 6: 3.77 / 4.31 / 3.55, 9: 3.68 / 3.80 / 3.64, 12: 3.56 /
# 3.33 / 3.80, 20: 3.26 / 3.95 / 4.82; on the true silhouette 12 moves the centre 2.2 px towards
# the wrist (cube 2.33 -> 3.41), where with the skin mask it moves it 1.4 px towards the fingers.
# Scenes where a face is larger than the hand: hand_contour select: finger_defects (see
# nodes/skin/hand_contour.hpp).
# Variant: graphs/ng2014_stereo_ar.dataset.yaml (this chain on pre-rendered, preloaded input, for
# throughput runs).
graph: ng2014_stereo_ar
nodes:
  - id: camera
    type: synthetic_stereo
    params: { sequence: palm_pose, calibration_out: stereo_rig.yml }
  - id: rect_left
    type: stereo_rectify
    inputs: { image: camera.left }
    params: { calibration: stereo_rig.yml, view: left }
  - id: rect_right
    type: stereo_rectify
    inputs: { image: camera.right, track: contour_right.contour@prev }
    params: { calibration: stereo_rig.yml, view: right }
  - id: skin_left
    type: skin_mask
    inputs: { image: rect_left.image, track: contour_left.contour@prev }
    params: { cb_min: 108, cb_max: 127, cr_min: 133, cr_max: 173, open_px: 11, close_px: 5,
              adapt: true }
  - id: skin_right
    type: skin_mask
    inputs: { image: rect_right.image, track: contour_right.contour@prev }
    params: { cb_min: 108, cb_max: 127, cr_min: 133, cr_max: 173, open_px: 11, close_px: 5,
              adapt: true }
  - id: contour_left
    type: hand_contour
    inputs: { mask: skin_left.mask, track: contour_left.contour@prev }
    params: { min_perimeter: 100, min_area: 300 }
  - id: contour_right
    type: hand_contour
    inputs: { mask: skin_right.mask, track: contour_right.contour@prev }
    params: { min_perimeter: 100, min_area: 300 }
  - id: features_left
    type: hand_features
    inputs: { contour: contour_left.contour }
    params: { defect_depth_px: 20, notch_fill_px: 20, plateau_px: 12, distal_ratio: 0.9 }
  - id: features_right
    type: hand_features
    inputs: { contour: contour_right.contour }
    params: { defect_depth_px: 20, notch_fill_px: 20, plateau_px: 12, distal_ratio: 0.9 }
  - id: points
    type: stereo_triangulate
    inputs: { left: features_left.features, right: features_right.features,
              left_image: rect_left.image, right_image: rect_right.image }
    params: { calibration: stereo_rig.yml, refine_px: 6, palm_channel: cr,
              image_point: left }
  # One-Euro filters of the three 3D points (not in the paper; --set smooth.bypass=true for its
  # per-frame pose). min_cutoff/beta chosen on palm_pose seed 4 (cube 5.8 -> 5.0 px), then
  # checked on the evaluated seed 1 (3.73 -> 3.63 px).
  - id: smooth
    type: points_filter
    inputs: { points: points.points }
    params: { min_cutoff: 1.0, beta: 0.05 }
  - id: pose
    type: hand_pose
    inputs: { points: smooth.points }
    params: { calibration: stereo_rig.yml, cube_mm: 50, axes_mm: 100 }
  # The render is the rectified left view's last reader (skin_left and points are its
  # ancestors), so it draws into that image instead of a copy (core/README.md, "Taking an input").
  - id: render
    type: ar_render
    inputs: { image: rect_left.image, pose: pose.pose, features: features_left.features }
  - id: video
    type: video_writer
    inputs: { image: render.image }
    params: { path: ng2014_ar.avi }
  - id: pose_log
    type: jsonl_writer
    inputs: { in: pose.pose }
    params: { path: pose.jsonl }
