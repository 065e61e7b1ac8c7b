graph: finger_count_mediapipe
evaluation: finger_count  # scored by the base graph's evaluation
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
    params: { uri: "${HANDFLOW_DATA:-../shared/data}/hands/finger-count/epsrc/5/*.jpg" }
  # Chosen on epsrc only (the tuning set): a permissive palm threshold with the landmark model's
  # presence (>= 0.5) as the hand check, and the flipped palm tried; hands found on epsrc:
  # 183 of 200 (0.5, not flipped), 184 (0.5, flipped), 188 (0.3), 192 (0.1). max_palms: 8 so
  # that max_hands below has palms to work on (the detector's default keeps the best one only).
  - id: palm
    type: mp_palm_detector
    inputs: { image: camera.image }
    params: { model: full, score_threshold: 0.1, nms_threshold: 0.3, max_palms: 8 }
  # max_hands: 4 (a scene may hold two hands and faces; a face's palm crop has no presence).
  - id: hand
    type: mp_hand_landmarks
    inputs: { image: camera.image, palms: palm.palms }
    params: { model: full, presence_threshold: 0.5, tracking: false, refine: 2, max_hands: 4,
              try_flipped: true }
  # Joint-angle thresholds chosen on epsrc (see landmark_finger_count.hpp); 183 of 200 exact there.
  - id: count
    type: landmark_finger_count
    inputs: { hands: hand.hands }
    params: { finger_flex_deg: 70, finger_mcp_deg: 70, thumb_flex_deg: 25, thumb_spread_deg: 10 }
  - id: counts
    type: jsonl_writer
    inputs: { in: count.counts }
    params: { path: finger_counts.jsonl }
  - id: landmarks
    type: jsonl_writer
    inputs: { in: hand.hands }
    params: { path: hands.jsonl }
  - id: overlay
    type: finger_count_overlay
    inputs: { image: camera.image, counts: count.counts }
  - id: frames
    type: image_writer
    inputs: { image: overlay.image }
    params: { path: "overlay/%04d.png" }
