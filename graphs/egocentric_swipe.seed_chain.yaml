graph: egocentric_swipe_seed_chain
description: >
  graphs/egocentric_swipe.yaml as it was before display_quad: the seed's screen chain (002_...,
  Sec. II-C..E: Canny, Hough, orientation/length filter, extension, intersections, corner
  selection by contrast, Harris refinement) and the fingertip smoothed by One-Euro alone. A
  variant kept for comparison (`handflow eval` gives its synthetic metrics); a test keeps every
  other node the same as in the base graph.
scheduler: { threads: 0, max_in_flight: 4 }
nodes:
  - id: camera
    type: synthetic_egocentric
    params: { sequence: gestures, repeat: 2, seed: 1, wallpaper: bright }
  # Screen region (Sec. II-C..E). Both Canny and Hough work only in the last region's box grown
  # by 25 % per side (the whole frame when there is none), and only the edges within 0.1 of the
  # region's smaller side from its sides vote (band_frac): the screen moves little between
  # frames, and the desk's texture and the screen's content were most of the votes. Screen chain
  # (node medians, one thread, the same run): 6.3-6.7 ms with neither, 5.1-5.2 with the Canny box,
  # 4.0 with the band as well; corner error 2.6372 -> 2.6538 px.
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
