# The processing chain of graphs/lack2014_hand_pose.kinect.yaml up to the Kalman filter, headless,
# logging lack_palm_center's PalmCircle per frame (palm.jsonl): the freenect plugin's end-to-end
# test (plugins/freenect/tests/fakenect_e2e_test.cpp) runs it through fakenect, and with
# `--swap camera=dataset_source` on the same frames rendered as PNGs, and compares the centres.
graph: lack2014_palm_kinect_test
plugins: ["${HANDFLOW_BUILD_DIR:-../build}/plugins/freenect.so"]
nodes:
  # overflow: block (not the live default drop_oldest): every recorded frame reaches the chain,
  # so the palm's @prev tracking sees the same frames as the dataset_source run it is compared to.
  - id: camera
    type: kinect_source
    overflow: block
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
  - id: log
    type: jsonl_writer
    inputs: { in: palm.palm }
    params: { path: palm.jsonl }
