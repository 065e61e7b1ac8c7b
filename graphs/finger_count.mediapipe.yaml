graph: finger_count
description: >
  graphs/finger_count.yaml with MediaPipe's hand models (plugin plugins/mediapipe_hands): the palm
  detector on every still image, the landmark model on each palm (up to 4 hands), and the fingers
  counted from the landmarks' joint angles (landmark_finger_count). Same node id (count) and the
  same evaluation: `handflow eval graphs/finger_count.mediapipe.yaml`. Models:
  scripts/fetch_mediapipe_models.sh. The plugin is looked up in ${HANDFLOW_BUILD_DIR:-../build}/plugins.
scheduler: { threads: 0, max_in_flight: 4 }
plugins: ["${HANDFLOW_BUILD_DIR:-../build}/plugins/mediapipe_hands.so"]
nodes:
  - id: camera
    type: video_source
    params: { uri: "${HANDFLOW_DATA:-../shared/data}/hands/finger-count/epsrc/5/*" }
  - id: palm
    type: mp_palm_detector
    inputs: { image: camera.image }
    params: { model: full, score_threshold: 0.5, nms_threshold: 0.3 }
  - id: hand
    type: mp_hand_landmarks
    inputs: { image: camera.image, palms: palm.palms }
    params: { model: full, presence_threshold: 0.5, tracking: false, refine: 2, max_hands: 4 }
  - id: count
    type: landmark_finger_count
    inputs: { hands: hand.hands }
  - id: counts
    type: jsonl_writer
    inputs: { in: count.counts }
    params: { path: finger_counts.jsonl }
  - id: landmarks
    type: jsonl_writer
    inputs: { in: hand.hands }
    params: { path: hands.jsonl }
