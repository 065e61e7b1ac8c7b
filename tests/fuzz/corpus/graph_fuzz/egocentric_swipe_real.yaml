graph: egocentric_swipe_real
description: >
  The fingertip and swipe part of graphs/egocentric_swipe.yaml on real video or images
  (`camera.uri`), with the whole image as the region of interest: the real hand datasets
  (TI1K, EgoGestAR) show no screen. Used by `handflow eval graphs/egocentric_swipe.yaml`.
scheduler: { threads: 0, max_in_flight: 4 }
nodes:
  - id: camera
    type: video_source
    params: { uri: "${HANDFLOW_DATA:-../shared/data}/hands/egogestar/testvideo_left_1.mp4" }
  # Eq. (1)'s box, its brighter Otsu luminance class (soil and wood behind real hands share the
  # skin's chroma but are darker) and the clipped glare on a sunlit finger. open_px and
  # tip_raw.cap_arc_px were chosen on the tuning part of the evaluation's split (TI1K images
  # 1-60 and the translation clip; grid open_px 3-11 x cap_arc_px 14-30, median index-tip error):
  # 9 and 18, tuning 8.44 px, held out (images 61-120, rotation and scale clips) 8.22 px; the
  # earlier 7 and 22 (chosen on every other image, a split by frame) give 10.10 / 9.09 px.
  - id: skin
    type: hand_skin_mask
    inputs: { image: camera.image }
    params: { luma_split: otsu, clip_luma: 250, open_px: 9 }
  - id: hand
    type: hand_contour
    inputs: { mask: skin.mask }
    params: { min_perimeter: 100, min_area: 1500 }
  - id: tip_raw
    type: pointing_fingertip
    inputs: { contour: hand.contour }
    params: { cap_arc_px: 18 }
  - id: tip
    type: one_euro_filter
    inputs: { tip: tip_raw.tip }
    params: { min_cutoff: 1.5, beta: 0.02 }
  # max_step: on EgoGestAR's curtain and corridor videos the skin mask often holds the background,
  # and the tip jumps between blobs; such a jump (0.15 of the frame in one frame) is a lost track.
  - id: swipe
    type: swipe_detector
    inputs: { tip: tip.tip }
    params: { window_s: 0.6, min_displacement: 0.25, refractory_s: 1.0, max_step: 0.15,
              ref_width: 640, ref_height: 480 }
  - id: events
    type: jsonl_writer
    inputs: { in: swipe.event }
    params: { path: swipes.jsonl, skip_empty: true }
