graph: egocentric_swipe_screen_frames_seed_chain
description: >
  The seed's screen-corner chain (002_..., Sec. II-C..E: Canny, Hough, orientation and length
  filter, extension, intersections, corner selection, Harris), as graphs/egocentric_swipe.yaml had
  it before display_quad, on the 8 real ESP32 frames of a laptop
  screen (../shared/data/esp32-cam/screen-frames/): writes the detected corners (corners.jsonl,
  one line per frame in file-name order; value null = no plausible screen) and an overlay PNG per
  frame. Still images: the per-frame refined corners, no smoothing over frames.
scheduler: { threads: 1, max_in_flight: 1 }
nodes:
  - id: camera
    type: video_source
    params: { uri: "${HANDFLOW_DATA:-../shared/data}/esp32-cam/screen-frames/*.jpg" }
  - id: edges
    type: canny_edges
    inputs: { image: camera.image }
    params: { blur_ksize: 5, low: 50, high: 150 }
  - id: hough
    type: hough_lines
    inputs: { edges: edges.edges }
    params: { rho: 1, theta_deg: 1, threshold: 80, min_length_frac: 0.15, max_gap: 25 }
  - id: oriented
    type: line_filter
    inputs: { lines: hough.lines }
    params: { max_angle_deg: 10, min_length_frac: 0.1 }
  - id: extended
    type: line_extend
    inputs: { lines: oriented.lines }
    params: { merge_px: 4 }
  - id: crossings
    type: line_intersections
    inputs: { lines: extended.lines }
  - id: corners
    type: screen_corners
    inputs: { points: crossings.points, image: camera.image, edges: edges.edges }
    params: { select: support, min_support: 0.7, max_lines: 100 }
  - id: screen
    type: harris_refine
    inputs: { image: camera.image, quad: corners.quad }
    params: { window_px: 4 }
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
