graph: calibrate_mono
description: >
  Mono checkerboard calibration of the ESP32 camera (002_..., Sec. II-A, II-B): every view of
  esp32-cam/calibration/ -> blur gate (Laplacian variance >= 120) and noise gate (residual <= 1.10 x
  the set's mean) -> preprocessing (gamma, vignette, denoise, unsharp; each can be neutralised by
  --set, e.g. gamma.gamma=1 vignette.k=0 denoise.method=none sharpen.amount=1) -> 9x6 inner
  corners with sub-pixel refinement (cornerSubPix half window 11) -> calibrateCamera -> out/calibrate_mono/esp32_mono.yml
  (camera_matrix, distortion_coefficients, rms, per_view, rejected views with their reasons).
scheduler: { threads: 0, max_in_flight: 4 }
nodes:
  - id: boards
    type: chessboard_source
    params: { left_glob: "${HANDFLOW_DATA:-../shared/data}/esp32-cam/calibration/*.jpg", mono: true }
  - id: blur
    type: blur_gate
    inputs: { image: boards.left }
    params: { min_variance: 120 }
  - id: noise
    type: noise_gate
    inputs: { image: boards.left }
    params: { factor: 1.10, reference_glob: "${HANDFLOW_DATA:-../shared/data}/esp32-cam/calibration/*.jpg" }
  - id: gamma
    type: gamma_lut
    inputs: { image: boards.left }
    params: { gamma: 1 }
  - id: vignette
    type: vignette_correct
    inputs: { image: gamma.image }
    params: { k: 0 }
  - id: denoise
    type: denoise
    inputs: { image: vignette.image }
    params: { method: none }
  - id: sharpen
    type: unsharp_mask
    inputs: { image: denoise.image }
    params: { amount: 1 }
  - id: grey
    type: to_grey
    inputs: { image: sharpen.image }
  - id: corners
    type: chessboard_corners
    inputs: { left: grey.image, name: boards.name }
    params: { cols: 9, rows: 6, subpix_window: 11 }
  - id: cleaned
    type: reject_views
    inputs: { corners: corners.corners, blur: blur.quality, noise: noise.quality }
  - id: calibrate
    type: calibrate_camera
    inputs: { corners: cleaned.corners }
    params: { path: esp32_mono.yml, cols: 9, rows: 6, square_mm: 25 }
  - id: quality
    type: jsonl_writer
    inputs: { in: noise.quality }
    params: { path: noise_quality.jsonl }
