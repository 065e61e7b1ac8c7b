# The Lack 2014 chain (graphs/lack2014_hand_pose.yaml) on real Intel SR305 depth recordings
# (../shared/data/hands/depth-sr305/, MIT): 16-bit PNGs in units of 0.125 mm, f = 476.007 px,
# c = (313.683, 242.755). Defaults to the open-spread-palm sequence 20210326-230536; another
# sequence: --set camera.dir=../shared/data/hands/depth-sr305/20210326-231615.
# There is no colour stream: the overlay is drawn on the depth map.
graph: lack2014_hand_pose_sr305
nodes:
  - id: camera
    type: depth_png_source
    params: { dir: "${HANDFLOW_DATA:-../shared/data}/hands/depth-sr305/20210326-230536",
              depth_unit_mm: 0.125, fps: 30 }
  - id: locate
    type: lack_hand_locate
    inputs: { depth: camera.depth, palm: kalman.palm@prev }
    params: { focal_px: 476.007 }
  - id: segment
    type: lack_depth_segment
    inputs: { depth: camera.depth, seed: locate.seed }
    params: { radius_px: 150, depth_band_mm: 100 }
  - id: morph
    type: lack_morphology
    inputs: { segment: segment.segment, palm: kalman.palm@prev, tips: tips.tips@prev }
  # candidate_ratio 0.8 (graph default 0.9): in frames 6-7 the hand points down and the forearm,
  # raised towards the camera, is wider in the image than the palm: the palm's distance peak is
  # 0.86-0.87 of the forearm's, so at 0.9 the forearm is the only candidate and takes the palm
  # centre (then the hull misses tips). 0.70-0.85 all gave five tips in 7 of 8 frames (frames 0-5
  # unchanged); chosen on this sequence, the only SR305 one with an open palm, so it is no held-out
  # figure. Against the hand-labelled tips (issue 24) one of those five was the forearm's end in
  # four frames; `handflow eval graphs/lack2014_hand_pose.sr305.yaml` scores the chain.
  - id: palm
    type: lack_palm_center
    inputs: { segment: morph.segment, depth: camera.depth }
    params: { candidate_ratio: 0.8 }
  - id: tips
    type: lack_fingertips
    inputs: { segment: morph.segment, palm: palm.palm, depth: camera.depth }
  - id: clusters
    type: lack_finger_clusters
    inputs: { segment: morph.segment, palm: palm.palm, tips: tips.tips }
  - id: joints
    type: lack_base_joints
    inputs: { clusters: clusters.clusters, palm: palm.palm }
  - id: numbering
    type: lack_finger_numbering
    inputs: { joints: joints.joints, palm: palm.palm }
  - id: kalman
    type: lack_kalman
    inputs: { fingers: numbering.fingers }
  - id: angles
    type: lack_joint_angles
    inputs: { fingers: kalman.fingers }
    params: { focal_px: 476.007, cx: 313.683, cy: 242.755 }
  - id: simulation
    type: hand_model_render
    inputs: { angles: angles.angles }
    params: { view: front, width: 480, height: 480 }
  - id: overlay
    type: lack_overlay
    inputs: { image: camera.depth, fingers: kalman.fingers, clusters: clusters.clusters,
              model: simulation.image }
  - id: frames
    type: image_writer
    inputs: { image: overlay.image }
    params: { path: "overlay/%06d.png" }
  - id: log
    type: jsonl_writer
    inputs: { in: angles.estimate }
    params: { path: pose.jsonl }
  - id: tips_log
    type: jsonl_writer
    inputs: { in: tips.tips }
    params: { path: tips.jsonl }
