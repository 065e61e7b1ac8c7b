graph: finger_count
description: >
  Finger counting on still images by the classical chain (issue 23): a coarse skin mask (eq. (1))
  gives hand boxes, a colour model learnt per hand from its box and its surroundings
  (box_skin_mask) segments each hand, and the palm circle on its silhouette counts the extended
  fingers (contour_finger_count). `camera.uri` is an image glob; a still image without a hand
  writes nothing (no invented count). `handflow eval graphs/finger_count.yaml` runs it on
  every set of hands/finger-count and the skin node on the Padova masks
  (graphs/finger_count.skin_padova.yaml). The MediaPipe chain: finger_count.mediapipe.yaml.
scheduler: { threads: 0, max_in_flight: 4 }
nodes:
  - id: camera
    type: video_source
    params: { uri: "${HANDFLOW_DATA:-../shared/data}/hands/finger-count/epsrc/5/*.jpg" }
  # Coarse: eq. (1)'s fixed box, only to say where hands may be (its IoU on Padova is 0.20).
  - id: coarse
    type: skin_mask
    inputs: { image: camera.image }
    params: { open_px: 5, close_px: 0 }
  # max_hands: 4: a scene may hold two hands and faces; the largest hand is scored on the
  # one-hand sets.
  - id: boxes
    type: skin_hand_boxes
    inputs: { mask: coarse.mask }
    params: { min_area_frac: 0.01, max_hands: 4, grow_frac: 0.1 }
  # The hand's own colours against its surroundings' (the node's defaults, as on Padova).
  - id: skin
    type: box_skin_mask
    inputs: { image: camera.image, boxes: boxes.boxes }
  # Chosen on epsrc only (the tuning set), exact counts of 200: valley_depth 0.2 / 0.3 / 0.45 /
  # 0.6: 150 / 155 / 157 / 156; circle_ratio 1.6 / 1.8 / 2.0: 149 / 155 / 143 (valley 0.3 / 0.45);
  # max_width 0.8: 157; box grow_frac 0.3 instead of 0.1: 128; a second box/skin pass: 145.
  - id: count
    type: contour_finger_count
    inputs: { mask: skin.mask, boxes: boxes.boxes }
    params: { circle_ratio: 1.8, min_width: 0.25, max_width: 1.0, valley_depth: 0.45 }
  - id: counts
    type: jsonl_writer
    inputs: { in: count.counts }
    params: { path: finger_counts.jsonl }
  - id: overlay
    type: finger_count_overlay
    inputs: { image: camera.image, counts: count.counts }
  - id: frames
    type: image_writer
    inputs: { image: overlay.image }
    params: { path: "overlay/%04d.png" }
