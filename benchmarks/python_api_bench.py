#!/usr/bin/env python3
"""What the Python API costs (issue 29's targets), in rounds, since the VM is shared:

1. Tapping a 640x480 image per frame, over the same graph run from Python without taps:
   test_source (640x480, 8UC3) -> null_sink, one thread; each round iterates over FRAMES frames
   without taps, then with tap=["src.image"] (an array per frame, which the loop only reads the
   shape of), interleaved; per frame = wall time / frames. Target <= 20 us per frame.
2. A Python pass-through node against the C++ identity in the same place: its p50 per call
   in handflow.bench's report (the scheduler's own timing of the node call, GIL and numpy
   conversion included), and the wall time per frame of both graphs. Target <= 30 us per call.

    PYTHONPATH=build/python python3 benchmarks/python_api_bench.py [ROUNDS] [FRAMES]
"""

import statistics
import sys
import tempfile
import time
from pathlib import Path

import handflow

ROUNDS = int(sys.argv[1]) if len(sys.argv) > 1 else 7
FRAMES = int(sys.argv[2]) if len(sys.argv) > 2 else 2000

SOURCE = """
graph: {name}
scheduler: {{ threads: 1, max_in_flight: 4 }}
nodes:
  - id: src
    type: test_source
    params: {{ frames: 1000000, width: 640, height: 480, pattern: black }}
"""


@handflow.node("bench_py_pass", inputs={"image": "Mat"}, outputs={"image": "Mat"})
def py_pass(image):
    return image


def graph(folder, name, body):
    path = Path(folder) / f"{name}.yaml"
    path.write_text(SOURCE.format(name=name) + body)
    return str(path)


def per_frame_us(g, out, tap):
    n = 0
    t = time.perf_counter()
    for f in g.run(frames=FRAMES, threads=1, out_dir=out, tap=tap):
        if tap:
            f[tap[0]].shape
        n += 1
    return (time.perf_counter() - t) / n * 1e6


def main():
    with tempfile.TemporaryDirectory() as d:
        grey = handflow.Graph(graph(d, "tap_cost", """
  - id: sink
    type: null_sink
    inputs: { in: src.image }
"""))
        cpp = graph(d, "cpp_pass", """
  - id: pass
    type: identity
    inputs: { in: src.image }
""")
        py = graph(d, "py_pass", """
  - id: pass
    type: bench_py_pass
    inputs: { image: src.image }
""")
        per_frame_us(grey, d, ["src.image"])  # warm the heap and the caches
        rows = []
        for r in range(ROUNDS):
            plain = per_frame_us(grey, d, [])
            tapped = per_frame_us(grey, d, ["src.image"])
            reports = {}
            for name, path in (("cpp", cpp), ("py", py)):
                rep = handflow.bench(path, frames=FRAMES, warmup=100, threads=1, out_dir=d)
                node = {n["id"]: n for n in rep["nodes"]}["pass"]
                reports[name] = (node["p50_us"], 1e6 / rep["fps"])
            rows.append((plain, tapped, tapped - plain, *reports["cpp"], *reports["py"]))
            print(f"round {r + 1}: no tap {plain:.1f} us/frame, tap {tapped:.1f} (+{tapped - plain:.1f});"
                  f" identity p50 {reports['cpp'][0]:.2f} us ({reports['cpp'][1]:.1f} us/frame),"
                  f" Python pass-through p50 {reports['py'][0]:.2f} us ({reports['py'][1]:.1f} us/frame)",
                  flush=True)
        med = [statistics.median(c) for c in zip(*rows)]
        print(f"median of {ROUNDS} rounds of {FRAMES} frames: tap cost {med[2]:.1f} us/frame "
              f"(no tap {med[0]:.1f}, tap {med[1]:.1f}); Python pass-through node p50 {med[5]:.2f} us "
              f"per call (C++ identity {med[3]:.2f} us); per frame {med[6]:.1f} vs {med[4]:.1f} us")


if __name__ == "__main__":
    main()
