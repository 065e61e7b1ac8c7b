graph: egocentric_swipe_live
description: >
  The egocentric system on the live ESP32 camera: its MJPEG-over-HTTP stream (set the URL with
  HANDFLOW_CAMERA_URL or --set camera.uri=http://<camera>:81/stream), the classical moving-hand
  fingertip and the swipe detector of graphs/egocentric_swipe_real_video.yaml (same nodes and
  parameters; the reasons for each are written there), swipe events to swipes.jsonl as they
  happen. Stop with Ctrl-C. For the MediaPipe landmarks instead, swap the fingertip chain as in
  graphs/egocentric_swipe.mediapipe_real_video.yaml. Capture-to-event latency:
  benchmarks/README.md ("The live ESP32 stream").
scheduler: { threads: 0, max_in_flight: 4 }
nodes:
  # The camera's MJPEG stream (CameraWebServer's http://<camera>:81/stream). A URL is a live
  # source: a capture thread reads it as fast as the camera sends, and when the graph falls
  # behind the oldest frame waiting is dropped (overflow: drop_oldest, queue_capacity 2), so a
  # swipe is judged on the newest frames, never on a growing backlog. The stream carries no
  # clock of its own: a frame's time is when it was captured.
  - id: camera
    type: video_source
    overflow: drop_oldest
    queue_capacity: 2
    params: { uri: "${HANDFLOW_CAMERA_URL:-http://192.168.4.1:81/stream}" }
  # The rest: graphs/egocentric_swipe_real_video.yaml, node for node
  # (tests/e2e/graph_variants_test.cpp keeps them in sync).
  - id: motion
    type: motion_mask
    inputs: { image: camera.image }
    params: { frame_gap: 3, diff_thr: 15, dilate_px: 25, compensate: true, match_gain: true,
              edge_tolerance_px: 0.45 }
  - id: hand
    type: hand_contour
    inputs: { mask: motion.mask }
    params: { min_perimeter: 100, min_area: 15000, select: largest_area }
  - id: tip_raw
    type: pointing_fingertip
    inputs: { contour: hand.contour }
    params: { cap_arc_px: 22 }
  - id: tracked
    type: tip_tracker
    inputs: { image: camera.image, tip: tip_raw.tip }
    params: { gate_px: 40, max_coast: 20, confirm: 3 }
  - id: tip
    type: one_euro_filter
    inputs: { tip: tracked.tip }
    params: { min_cutoff: 1.5, beta: 0.02, max_jump_px: 100 }
  - id: swipe
    type: swipe_detector
    inputs: { tip: tip.tip }
    params: { window_s: 1.5, min_displacement: 0.25, dominance: 3.0, straightness: 0.8,
              refractory_s: 1.0, max_gap_s: 0.15, settle_s: 0.3, rest: 0.03, max_step: 0.25,
              shape_hold_s: 0.5, shape_turn: 0.1, shape_quiet_s: 1.5,
              ref_width: 640, ref_height: 480 }
  - id: events
    type: jsonl_writer
    inputs: { in: swipe.event }
    params: { path: swipes.jsonl, skip_empty: true }
