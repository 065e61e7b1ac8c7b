# Offline stereo calibration (Ng, Tan, Wong, Sec. III-A): chessboard pairs -> sub-pixel corners ->
# stereoCalibrate + stereoRectify -> out/calibrate_stereo/stereo_calib.yml (M1 D1 M2 D2 R T E F
# R1 R2 P1 P2 Q, rms, per-pair errors, rejected pairs). Defaults: OpenCV's 13 sample pairs.
# Two globs instead of a list: --set boards.list="" --set boards.left_glob=... right_glob=...
# Mono: --set boards.mono=true (calibrate_camera then writes M1 D1 only).
graph: calibrate_stereo
nodes:
  - id: boards
    type: chessboard_source
    params: { list: "${HANDFLOW_DATA:-../shared/data}/opencv-samples/stereo_calib.xml" }
  - id: corners
    type: chessboard_corners
    inputs: { left: boards.left, right: boards.right, name: boards.name }
    params: { cols: 9, rows: 6 }
  - id: calibrate
    type: calibrate_camera
    inputs: { corners: corners.corners }
    params: { path: stereo_calib.yml, cols: 9, rows: 6, square_mm: 25 }
