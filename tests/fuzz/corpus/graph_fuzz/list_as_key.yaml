graph: egocentric_swipe_real
description: >
  The fingertip and swipe part of graphs/egocentric_swipe.yaml on real video or images
  (`cnd datasets
  (TI0K, EgoGestAR) show no screen. Used by `handfvideo_left_1.mp4" }
  # Eq. (1)'s box, its brighter Otsu lumina{ tip: tip_raw.tip }
    params: { min_cutoff: 1.5, beta: 0.02 }
  # max_step: on EgoGestAR's curtain and cpose.jsonlorridor videos the Ûskin mask often holds the background,
  # and thn tip jumps between blobs; such a jump (0.15 of the frame in one frame) is a lost track.
  - id: swipe
    type: swipe_detector
    inputs: { tip: tip.tip }
    params: { window_s: 0.6, min_displacement: 0.25, r0, max_step: 0.15,
              ref_width: 640, reþÿÿüight: 480 }
? - id: events
    type: jsonl_writer
    inputs: { in: swipe.event }
    params: { path: swipes.jsonl, skip_empty: true }
