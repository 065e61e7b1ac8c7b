graph: egocentric_swipe_mediapipe
evaluation: egocentric_swipe  # scored by the base graph's evaluation
description: >
  graphs/egocentric_swipe.yaml with MediaPipe's hand models for the fingertip (plugin
  plugins/mediapipe_hands): the palm detector runs when the landmark node is not tracking, the
  landmark model gives 21 keypoints, and landmark 8 inside the screen region is the tip, in place
  of the classical skin/contour/hull chain. Same node ids (tip_raw, tip) and the same evaluation:
  `handflow eval graphs/egocentric_swipe.mediapipe.yaml` (real data: egocentric_swipe.mediapipe_real.yaml).
  Models: scripts/fetch_mediapipe_models.sh. The plugin is looked up in ${HANDFLOW_BUILD_DIR:-../build}/plugins.
scheduler: { threads: 0, max_in_flight: 4 }
plugins: ["${HANDFLOW_BUILD_DIR:-../build}/plugins/mediapipe_hands.so"]
nodes:
  - id: camera
    type: synthetic_egocentric
    params: { sequence: gestures, repeat: 2, seed: 1 }
  # Screen region (Sec. II-C..E)
  - id: edges
    type: canny_edges
    inputs: { image: camera.frame, region: roi.region@prev }
    params: { blur_ksize: 5, low: 50, high: 150, search_margin_frac: 0.25 }
  - id: hough
    type: hough_lines
    inputs: { edges: edges.edges, region: roi.region@prev }
    params: { rho: 1, theta_deg: 1, threshold: 80, min_length_frac: 0.15, max_gap: 25,
              search_margin_frac: 0.25, band_frac: 0.1 }
  - id: oriented
    type: line_filter
    inputs: { lines: hough.lines }
    params: { max_angle_deg: 10, min_length_frac: 0.1 }
  - id: extended
    type: line_extend
    inputs: { lines: oriented.lines }
  - id: crossings
    type: line_intersections
    inputs: { lines: extended.lines }
  - id: corners
    type: screen_corners
    inputs: { points: crossings.points, image: camera.frame }
    params: { select: contrast, min_contrast: 25 }
  - id: refined
    type: harris_refine
    inputs: { image: camera.frame, quad: corners.quad }
    params: { window_px: 4, block_size: 2, ksize: 3, k: 0.04 }
  - id: pose
    type: screen_pose
    inputs: { quad: refined.quad }
    params: { width_mm: 344, height_mm: 194, fx: 560, fy: 560 }
  - id: roi
    type: screen_region
    inputs: { quad: refined.quad }
    params: { alpha: 0.25, hold_frames: 15 }
  # Fingertip inside the region: MediaPipe hand landmarks (plugins/mediapipe_hands)
  - id: palm
    type: mp_palm_detector
    inputs: { image: camera.frame, skip: hand.landmarks@prev }
    params: { model: lite, score_threshold: 0.5, nms_threshold: 0.3 }
  - id: hand
    type: mp_hand_landmarks
    inputs: { image: camera.frame, palms: palm.palms }
    params: { model: lite, presence_threshold: 0.5 }
  - id: tip_raw
    type: mp_index_fingertip
    inputs: { landmarks: hand.landmarks, region: roi.region }
    params: { require_region: true }
  - id: tip
    type: one_euro_filter
    inputs: { tip: tip_raw.tip }
    params: { min_cutoff: 1.5, beta: 0.02 }
  # Swipes (Sec. III-D)
  - id: swipe
    type: swipe_detector
    inputs: { tip: tip.tip, region: roi.region }
    params: { window_s: 0.3, min_displacement: 0.25, refractory_s: 0.4 }
  - id: events
    type: jsonl_writer
    inputs: { in: swipe.event }
    params: { path: swipes.jsonl, skip_empty: true }
  - id: overlay
    type: swipe_overlay
    inputs: { image: camera.frame, region: roi.region, tip: tip.tip, event: swipe.event }
  - id: video
    type: video_writer
    inputs: { image: overlay.image }
    params: { path: overlay.avi, fps: 30 }
