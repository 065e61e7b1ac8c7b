# The 3D hand pose system of Lack 2014 (graphs/lack2014_hand_pose.yaml, chapter 3) on a real
# Kinect v1 through the freenect plugin (plugins/freenect, issue 28): the same chain with the
# synthetic camera swapped for kinect_source (BGR 640x480, depth in mm registered to it, 30 fps,
# live: drop-oldest). Build with libfreenect-dev installed; the plugin is looked up in
# ${HANDFLOW_BUILD_DIR:-../build}/plugins. Outputs (out/lack2014_hand_pose_kinect/) as the base
# graph's: overlay.avi, pose.jsonl, overlay/NNNNNN.png every 50th frame. Live, so no evaluation
# (there is no ground truth); Ctrl-C stops it.
#   handflow run graphs/lack2014_hand_pose.kinect.yaml
# Without a device, a fakenect recording (e.g. of the synthetic world) plays through it:
#   handflow render-dataset rgbd occlusion_1 /tmp/occ1.fakenect --format fakenect
#   LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/fakenect FAKENECT_PATH=/tmp/occ1.fakenect \
#     handflow run graphs/lack2014_hand_pose.kinect.yaml
graph: lack2014_hand_pose_kinect
plugins: ["${HANDFLOW_BUILD_DIR:-../build}/plugins/freenect.so"]
nodes:
  # A live source: frames the graph cannot keep up with are dropped (oldest first, counted).
  - id: camera
    type: kinect_source
    params: { device: 0, depth: auto, tilt_deg: 0, led: green }
  - id: locate
    type: lack_hand_locate
    inputs: { depth: camera.depth, palm: kalman.palm@prev }
  # 55 px is the thesis' radius for its camera; a Kinect (f = 525 px, as the synthetic one) sees
  # a hand reaching 100 mm from the palm centre at 700-750 mm as 70-75 px, and the seed (the palm centre)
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
  # base/middle/top 4.4/4.6/4.4 deg on the tuning seeds 1-5, 4.7/4.0/5.2 on the held-out seeds
  # 6-10, against Algorithms 8-10's 20.5/24.7/21.3; ~0.5 ms a frame); abduction from the
  # fingers' fan in the hand's frame (4.5 deg, occlusion_1..4); `--set angles.depth_fit=false`
  # gives Algorithms 8-10 alone (= lack_joint_angles).
  - id: angles
    type: lack_depth_angles
    inputs: { fingers: kalman.fingers, clusters: clusters.clusters, depth: camera.depth }
    params: { depth_fit: true }
  - id: simulation
    type: hand_model_render
    inputs: { angles: angles.angles }
    params: { view: front, width: 480, height: 480 }
  - id: overlay
    type: lack_overlay
    inputs: { image: camera.color, fingers: kalman.fingers, clusters: clusters.clusters,
              model: simulation.image }
  - id: video
    type: video_writer
    inputs: { image: overlay.image }
    params: { path: overlay.avi }
  - id: frames
    type: image_writer
    inputs: { image: overlay.image }
    params: { path: "overlay/%06d.png", every: 50 }
  - id: log
    type: jsonl_writer
    inputs: { in: angles.estimate }
    params: { path: pose.jsonl }
