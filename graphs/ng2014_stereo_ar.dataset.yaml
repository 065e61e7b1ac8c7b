# graphs/ng2014_stereo_ar.yaml on pre-rendered, preloaded input, for throughput runs: the serial
# synthetic_stereo camera (~13 ms a pair) caps the 2-thread rate of the live graph, and the video
# and JSONL writers (serial) are left out, so the pairs-per-second ratio of 2 threads to 1 shows
# the two views' chains (and successive frames) running in parallel. The processing nodes and
# their parameters are those of graphs/ng2014_stereo_ar.yaml. First render the input (the
# recording's true rig is its calibration.yml):
#   handflow render-dataset stereo palm_pose out/ng2014_palm_pose --frames 200
#   handflow bench graphs/ng2014_stereo_ar.dataset.yaml --frames 2000 --threads 1   (and 2)
# preload decodes the PNGs into memory in open() (~1.9 MB a pair; bounded by
# camera.max_preload_mb), its time is printed on stderr, outside the frame timings; loop replays
# the frames. The tracking windows (`track` inputs) as in graphs/ng2014_stereo_ar.yaml. Not an
# evaluation graph (no ground truth is scored): its name differs.
graph: ng2014_stereo_ar_dataset
nodes:
  - id: camera
    type: dataset_source
    params: { dir: out/ng2014_palm_pose, preload: true, loop: true }
  - id: rect_left
    type: stereo_rectify
    inputs: { image: camera.left }
    params: { calibration: out/ng2014_palm_pose/calibration.yml, view: left }
  - id: rect_right
    type: stereo_rectify
    inputs: { image: camera.right, track: contour_right.contour@prev }
    params: { calibration: out/ng2014_palm_pose/calibration.yml, view: right }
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
    params: { calibration: out/ng2014_palm_pose/calibration.yml, refine_px: 6, palm_channel: cr,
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
    params: { calibration: out/ng2014_palm_pose/calibration.yml, cube_mm: 50, axes_mm: 100 }
  - id: render
    type: ar_render
    inputs: { image: rect_left.image, pose: pose.pose, features: features_left.features }
