graph: egocentric_swipe_screen_frames
description: >
  The screen region of the egocentric system on still frames (default: the 8 real ESP32 frames of
  a laptop in ../shared/data/esp32-cam/screen-frames/; any glob with --set camera.uri=...):
  line segments (FastLineDetector on a 4x downscaled copy) -> candidate quadrilaterals of two
  near-horizontal and two near-vertical lines -> each moved onto the lit picture's edge and
  checked on grey-level profiles along every side and at every corner (nodes/screen/display_quad.hpp).
  Writes corners.jsonl (one line per image in file-name order; value.corners = [tl, tr, br, bl],
  value null = no convincing screen) and an overlay PNG per image. `handflow eval` scores it
  against tests/data/screen_frames_labels.json. The seed's own chain (Canny, Hough, intersections,
  Harris) is graphs/egocentric_swipe_screen_frames.seed_chain.yaml.
scheduler: { threads: 1, max_in_flight: 1 }
nodes:
  - id: camera
    type: video_source
    params: { uri: "${HANDFLOW_DATA:-../shared/data}/esp32-cam/screen-frames/*.jpg" }
  - id: grey
    type: to_grey
    inputs: { image: camera.image }
  - id: segments
    type: line_segments
    inputs: { image: grey.image }
    params: { scale: 4 }
  - id: screen
    type: display_quad
    inputs: { lines: segments.lines, image: grey.image }
  - id: log
    type: jsonl_writer
    inputs: { in: screen.quad }
    params: { path: corners.jsonl }
  - id: overlay
    type: swipe_overlay
    inputs: { image: camera.image, region: screen.quad }
  - id: png
    type: image_writer
    inputs: { image: overlay.image }
    params: { path: "overlay/%02d.png" }
