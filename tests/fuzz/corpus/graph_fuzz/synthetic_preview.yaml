graph: synthetic_preview
description: The synthetic Kinect-like sensor on its own; colour video, depth frames and ground truth.
scheduler: { threads: 0, max_in_flight: 4 }
nodes:
  - id: camera
    type: synthetic_rgbd
    params: { sequence: occlusion_1, seed: 1 }
  - id: video
    type: video_writer
    inputs: { image: camera.color }
    params: { path: color.avi, fps: 30 }
  - id: depth
    type: image_writer
    inputs: { image: camera.depth }
    params: { path: "depth/%06d.png", every: 10 }
  - id: truth
    type: jsonl_writer
    inputs: { in: camera.truth }
    params: { path: truth.jsonl }
