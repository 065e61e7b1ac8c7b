graph: finger_count_skin_padova
description: >
  The skin nodes of graphs/finger_count.yaml on the Padova hand benchmark (hands/skin-masks):
  box_skin_mask seeded by the benchmark's own hand boxes (det/), and eq. (1) (skin_mask, the
  baseline) beside it. Run by `handflow eval graphs/finger_count.yaml` for skin_iou.padova.
scheduler: { threads: 0, max_in_flight: 4 }
nodes:
  - id: camera
    type: video_source
    params: { uri: "${HANDFLOW_DATA:-../shared/data}/hands/skin-masks/rgb/*.jpg" }
  - id: boxes
    type: hand_box_files
    inputs: { image: camera.image }
    params: { glob: "${HANDFLOW_DATA:-../shared/data}/hands/skin-masks/det/*.txt" }
  - id: skin
    type: box_skin_mask
    inputs: { image: camera.image, boxes: boxes.boxes }
  - id: eq1
    type: skin_mask
    inputs: { image: camera.image }
    params: { open_px: 0, close_px: 0 }
