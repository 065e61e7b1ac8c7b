# graphs/lack2014_hand_pose.yaml without the 3D model render, the overlay and the writers: the
# processing chain alone, for `handflow eval` (the same evaluator: the graph name is the same) and
# for throughput runs, e.g. on pre-rendered input:
#   handflow render-dataset rgbd occlusion_1 out/occ1
#   handflow bench graphs/lack2014_hand_pose.headless.yaml --swap camera=dataset_source \
#     --set camera.dir=out/occ1 --set camera.loop=true --set camera.preload=true --threads 2
# (preload decodes the PNGs into memory before the run, ~1.8 MB a frame, bounded by
# camera.max_preload_mb; the time it took is printed on stderr, outside the frame timings)
graph: lack2014_hand_pose
nodes:
  - id: camera
    type: synthetic_rgbd
    params: { sequence: occlusion_1, repeat: 1, seed: 1 }
  - id: locate
    type: lack_hand_locate
    inputs: { depth: camera.depth, palm: kalman.palm@prev }
  # 55 px is the thesis' radius for its camera; the synthetic Kinect (f = 525 px) sees a hand
  # reaching 100 mm from the palm centre at 700-750 mm as 70-75 px, and the seed (the palm centre)
  # lies below the hand's middle, so the disc is widened to keep the fingertips.
  - id: segment
    type: lack_depth_segment
    inputs: { depth: camera.depth, seed: locate.seed }
    params: { radius_px: 100, depth_band_mm: 100 }
  - id: morph
    type: lack_morphology
    inputs: { segment: segment.segment, palm: kalman.palm@prev, tips: tips.tips@prev }
    params: { dilate_px: 5, erode_px: 5, cut_px: 2 }
  - id: palm
    type: lack_palm_center
    inputs: { segment: morph.segment, depth: camera.depth }
  - id: tips
    type: lack_fingertips
    inputs: { segment: morph.segment, palm: palm.palm, depth: camera.depth }
  - id: clusters
    type: lack_finger_clusters
    inputs: { segment: morph.segment, palm: palm.palm, tips: tips.tips }
    params: { eps: 2.5, min_pts: 4 }
  - id: joints
    type: lack_base_joints
    inputs: { clusters: clusters.clusters, palm: palm.palm }
  - id: numbering
    type: lack_finger_numbering
    inputs: { joints: joints.joints, palm: palm.palm }
  - id: kalman
    type: lack_kalman
    inputs: { fingers: numbering.fingers }
  # Angles: the finger model fitted to each finger's depth pixels (lateral_bend angle error
  # base/middle/top 4.2/6.8/6.0 deg against Algorithms 8-10's 20.5/24.7/21.3; ~0.5 ms a frame);
  # `--set angles.depth_fit=false` gives the thesis' Algorithms 8-10 alone (= lack_joint_angles).
  - id: angles
    type: lack_depth_angles
    inputs: { fingers: kalman.fingers, clusters: clusters.clusters, depth: camera.depth }
    params: { depth_fit: true }
