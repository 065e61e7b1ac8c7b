graph: egocentric_swipe
description: >
  The egocentric (ESP32 first-person view) system of 002_...: the screen region (line segments,
  candidate quadrilaterals checked on the lit picture's edges; the seed's Canny/Hough/Harris chain
  is egocentric_swipe.seed_chain.yaml), smoothed over frames; the screen pose by PnP; the index fingertip inside the region (skin mask,
  contour, hull, One-Euro smoothing); swipe commands left/right/up/down as JSONL and an overlay.
  Runs on synthetic_egocentric by default; `handflow eval` scores it (nodes/eval/egocentric_eval.cpp).
scheduler: { threads: 0, max_in_flight: 4 }
nodes:
  # Bright display content: on the dark wallpapers most real and synthetic displays show, the
  # fingertip stage fails even with the true screen (111 px median on the quick
  # evaluation) and the screen chain finds the lit area less often; `handflow eval` reports those
  # runs as *.dark_wallpaper beside these.
  - id: camera
    type: synthetic_egocentric
    params: { sequence: gestures, repeat: 2, seed: 1, wallpaper: bright }
  # Screen region (Sec. II-C..E), as on real frames: line segments (FastLineDetector on a 4x
  # downscaled copy, only around the last screen when there is one), candidate quadrilaterals of
  # two near-horizontal and two near-vertical lines, each moved onto the lit picture's edge and
  # checked along every side and at every corner; the last frame's quad is tried first
  # (nodes/screen/display_quad.hpp). The seed's chain (Canny, Hough, intersections, Harris) is
  # graphs/egocentric_swipe.seed_chain.yaml.
  - id: grey
    type: to_grey
    inputs: { image: camera.frame }
  - id: segments
    type: line_segments
    inputs: { image: grey.image, region: roi.region@prev }
    params: { scale: 4 }
  - id: refined
    type: display_quad
    inputs: { lines: segments.lines, image: grey.image, prior: roi.region@prev }
    # Tracked in video, fitting whole sides first gives fewer wrong quads in the hover runs
    # (67 vs 83 of 240 frames) and meets the corner target (1.89 px vs 3.14 px); on still
    # frames the default (corners) gives fewer (benchmarks/README, issue 21).
    params: { fit: sides_then_corners }
  - id: pose
    type: screen_pose
    inputs: { quad: refined.quad }
    params: { width_mm: 344, height_mm: 194, fx: 560, fy: 560 }
  - id: roi
    type: screen_region
    inputs: { quad: refined.quad }
    params: { alpha: 0.25, hold_frames: 15 }
  # Fingertip inside the region (Sec. II-F)
  - id: skin
    type: skin_mask
    inputs: { image: camera.frame }
  - id: inroi
    type: region_mask
    inputs: { mask: skin.mask, region: roi.region }
  - id: hand
    type: hand_contour
    inputs: { mask: inroi.mask }
    params: { min_perimeter: 60, min_area: 150 }
  - id: tip_raw
    type: pointing_fingertip
    inputs: { contour: hand.contour, region: roi.region }
  # As in egocentric_swipe_real_video.yaml: tip_tracker follows the last good tip (Lucas-Kanade)
  # through frames where the detection is missing or jumps to another part of the hand (a
  # detection 40 px off the track has to come 3 times in a row to restart it); with the harder
  # displays a two-frame jump towards the screen's top edge made a stray swipe in the wander run.
  - id: tracked
    type: tip_tracker
    inputs: { image: camera.frame, tip: tip_raw.tip }
    params: { gate_px: 40, max_coast: 20, confirm: 3 }
  - id: tip
    type: one_euro_filter
    inputs: { tip: tracked.tip }
    params: { min_cutoff: 1.5, beta: 0.02 }
  # Swipes (Sec. III-D)
  # max_step 0.25 as in egocentric_swipe_real_video.yaml: a finger does not cross a quarter of the
  # screen in one frame, a fingertip detection jumping to another part of the hand does.
  - id: swipe
    type: swipe_detector
    inputs: { tip: tip.tip, region: roi.region }
    params: { window_s: 0.3, min_displacement: 0.25, refractory_s: 0.4, max_step: 0.25 }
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
