#!/usr/bin/env python3
"""A Python node that draws on frames, in a graph beside the C++ nodes.

    PYTHONPATH=build/python python3 python/examples/draw_node.py

The synthetic RGB-D camera's colour frames get the true fingertips (from the ground truth the
camera emits) drawn by a Python node with OpenCV; a C++ video_writer writes the result to
out/draw_node/overlay.avi. The node is serial and holds the GIL while it draws; the camera and
the writer run on the graph's threads.
"""

import cv2
import numpy as np

import handflow


@handflow.node("draw_true_tips", inputs={"image": "Mat", "truth": "GroundTruth"},
               outputs={"image": "Mat"}, params={"radius": {"default": 6, "min": 1, "max": 50}})
def draw_true_tips(image, truth, radius):
    """Draws the ground truth's visible fingertips on the colour frame."""
    if image is None:
        return None
    out = np.array(image)  # the input is a read-only view of the packet: draw on a copy
    # truth is the GroundTruth packet's JSON form: fingers -> {visible, joints2d: {tip: [x, y]}}
    for finger in (truth or {}).get("fingers", {}).values():
        tip = finger["joints2d"].get("tip")
        if finger["visible"] and tip:
            cv2.circle(out, (round(tip[0]), round(tip[1])), radius, (0, 255, 255), 2)
    return out


GRAPH = """
graph: draw_node
nodes:
  - id: camera
    type: synthetic_rgbd
    params: { sequence: palm_pose, frames: 60 }
  - id: draw
    type: draw_true_tips
    inputs: { image: camera.color, truth: camera.truth }
    params: { radius: 8 }
  - id: video
    type: video_writer
    inputs: { image: draw.image }
    params: { path: overlay.avi, fps: 30 }
"""

if __name__ == "__main__":
    import pathlib
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        path = pathlib.Path(d) / "draw_node.yaml"
        path.write_text(GRAPH)
        g = handflow.Graph(str(path))
        n = sum(1 for _ in g.run(out_dir="out/draw_node"))
    print(f"{n} frames drawn; out/draw_node/overlay.avi")
