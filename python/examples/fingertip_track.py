#!/usr/bin/env python3
"""Runs the egocentric swipe graph on a video and plots the fingertip's track.

    PYTHONPATH=build/python python3 python/examples/fingertip_track.py [VIDEO] [--out track.png]

VIDEO defaults to the graph's own clip (EgoGestAR's testvideo_left_1.mp4 under $HANDFLOW_DATA).
Prints one line per swipe; with matplotlib installed, draws the track over the first frame
(the colour runs from the first frame to the last) and writes it to --out.
"""

import argparse

import handflow

p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
p.add_argument("video", nargs="?", help="a video file (default: the graph's clip)")
p.add_argument("--graph", default="graphs/egocentric_swipe_real_video.yaml")
p.add_argument("--out", default="out/fingertip_track.png")
args = p.parse_args()

g = handflow.Graph(args.graph, set={"camera.uri": args.video} if args.video else {})
first, track = None, []  # (frame, x, y)
for f in g.run(out_dir="out/fingertip_track", tap=["camera.image", "tip.tip", "swipe.event"]):
    if first is None and f["camera.image"] is not None:
        first = f["camera.image"].copy()  # kept beyond the loop: copy (arrays are views)
    if f["tip.tip"]:
        track.append((f["frame"], f["tip.tip"]["x"], f["tip.tip"]["y"]))
    if f["swipe.event"]:
        print(f"frame {f['frame']} (t = {f['t']:.2f} s): swipe {f['swipe.event']}")
print(f"{len(track)} frames with a fingertip")

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    raise SystemExit("matplotlib is not installed: no plot (apt-get install python3-matplotlib)")

fig, ax = plt.subplots(figsize=(8, 6))
if first is not None:
    ax.imshow(first[:, :, ::-1])  # BGR -> RGB
if track:
    frames, xs, ys = zip(*track)
    ax.plot(xs, ys, color="white", linewidth=0.8, alpha=0.6)
    sc = ax.scatter(xs, ys, c=frames, cmap="viridis", s=12)
    fig.colorbar(sc, ax=ax, label="frame")
ax.set_title(f"{g.name}: fingertip track")
fig.savefig(args.out, dpi=100, bbox_inches="tight")
print(f"wrote {args.out}")
