# The second process of graphs/ng2014_stereo_ar.yaml split over DDS (plugins/dds, issue 30): the
# left and right views from graphs/ng2014_stereo_ar.dds_camera.yaml's topics, then the chain of
# the one-process graph, node for node (its comments explain the parameters). Frame f here is the
# camera's frame f (the index travels in the image header), so the stereo join and the @prev
# tracking windows pair as in one process; the stream ends when the camera's does. The rig is the
# camera graph's: ../ng2014_stereo_ar_dds_camera/stereo_rig.yml under this run's output folder,
# i.e. out/ng2014_stereo_ar_dds_camera/stereo_rig.yml (run both with the default --out, or give
# them sibling folders named after the graphs).
graph: ng2014_stereo_ar_dds_rest
plugins: ["${HANDFLOW_BUILD_DIR:-../build}/plugins/dds.so"]
nodes:
  - id: camera_left
    type: dds_subscribe
    params: {topic: ng2014_stereo_ar/camera/left, message: image, reliability: reliable, depth: 4}
  - id: camera_right
    type: dds_subscribe
    params: {topic: ng2014_stereo_ar/camera/right, message: image, reliability: reliable, depth: 4}
  - id: rect_left
    type: stereo_rectify
    inputs: {image: camera_left.out}
    params: {calibration: ../ng2014_stereo_ar_dds_camera/stereo_rig.yml, view: left}
  - id: rect_right
    type: stereo_rectify
    inputs: {image: camera_right.out, track: contour_right.contour@prev}
    params: {calibration: ../ng2014_stereo_ar_dds_camera/stereo_rig.yml, view: right}
  - id: skin_left
    type: skin_mask
    inputs: {image: rect_left.image, track: contour_left.contour@prev}
    params: {cb_min: 108, cb_max: 127, cr_min: 133, cr_max: 173, open_px: 11, close_px: 5, adapt: true}
  - id: skin_right
    type: skin_mask
    inputs: {image: rect_right.image, track: contour_right.contour@prev}
    params: {cb_min: 108, cb_max: 127, cr_min: 133, cr_max: 173, open_px: 11, close_px: 5, adapt: true}
  - id: contour_left
    type: hand_contour
    inputs: {mask: skin_left.mask, track: contour_left.contour@prev}
    params: {min_perimeter: 100, min_area: 300}
  - id: contour_right
    type: hand_contour
    inputs: {mask: skin_right.mask, track: contour_right.contour@prev}
    params: {min_perimeter: 100, min_area: 300}
  - id: features_left
    type: hand_features
    inputs: {contour: contour_left.contour}
    params: {defect_depth_px: 20, notch_fill_px: 20, plateau_px: 12, distal_ratio: 0.9}
  - id: features_right
    type: hand_features
    inputs: {contour: contour_right.contour}
    params: {defect_depth_px: 20, notch_fill_px: 20, plateau_px: 12, distal_ratio: 0.9}
  - id: points
    type: stereo_triangulate
    inputs: {left: features_left.features, right: features_right.features, left_image: rect_left.image, right_image: rect_right.image}
    params: {calibration: ../ng2014_stereo_ar_dds_camera/stereo_rig.yml, refine_px: 6, palm_channel: cr, image_point: left}
  - id: smooth
    type: points_filter
    inputs: {points: points.points}
    params: {min_cutoff: 1.0, beta: 0.05}
  - id: pose
    type: hand_pose
    inputs: {points: smooth.points}
    params: {calibration: ../ng2014_stereo_ar_dds_camera/stereo_rig.yml, cube_mm: 50, axes_mm: 100}
  - id: render
    type: ar_render
    inputs: {image: rect_left.image, pose: pose.pose, features: features_left.features}
  - id: video
    type: video_writer
    inputs: {image: render.image}
    params: {path: ng2014_ar.avi}
  - id: pose_log
    type: jsonl_writer
    inputs: {in: pose.pose}
    params: {path: pose.jsonl}
