# Diagnostic variant of graphs/ng2014_stereo_ar.yaml: the left view's hand contour comes from the
# true hand silhouette (synthetic_stereo's `mask`, rectified like the image) instead of the skin
# mask; everything else is that graph's. It answers "how good is the rest of the chain when the
# left view is segmented perfectly" (not a system: real cameras have no true mask). The right view
# keeps its skin mask (camera.mask_right would replace it the same way).
# `handflow eval` scores it like the real graph (same graph name); a test (graph_variants_test)
# keeps every node but the left mask the same as in graphs/ng2014_stereo_ar.yaml. Palm_pose cube
# error px, seeds 1 / 3 / 4 (the default scene first):
#   as is (2026-12-22, the stereo graph's parameters: skin_right adapt, plateau_px 12,
#          distal_ratio 0.9, image_point left)                               3.44 / 3.15 / 2.94
# and before the file was brought back in line with that graph (2026-12-20, without adapt,
# plateau_px and distal_ratio):
#   image_point: mean                                                        3.73 / 3.39 / 2.98
#   --set points.image_point=left                                            3.04 / 2.28 / 2.63
#   --set points.image_point=left --set features_left.distal_ratio=0.9
#         --set features_right.distal_ratio=0.9                              2.33 / 2.20 / 2.30
# (the real graph, 2026-12-20: 3.91 / 6.82 / 2.98). Why image_point left wins here: the true palm centre lies
# on the left camera's line of sight (see nodes/eval/ng2014_eval.cpp), and the right view's
# silhouette centre is the hand's mid-thickness centre seen 60 mm to the side (parallax: +3.4 px
# in x in the right view even with its true silhouette), which `mean` averages in.
graph: ng2014_stereo_ar_true_silhouette
evaluation: ng2014_stereo_ar  # scored by the base graph's evaluation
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
  # The true silhouette in place of the left view's skin mask (camera.mask, rectified nearest).
  - id: mask_left
    type: stereo_rectify
    inputs: { image: camera.mask }
    params: { calibration: stereo_rig.yml, view: left, interpolation: nearest }
  - id: skin_right
    type: skin_mask
    inputs: { image: rect_right.image, track: contour_right.contour@prev }
    params: { cb_min: 108, cb_max: 127, cr_min: 133, cr_max: 173, open_px: 11, close_px: 5,
              adapt: true }
  - id: contour_left
    type: hand_contour
    inputs: { mask: mask_left.image, track: contour_left.contour@prev }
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
