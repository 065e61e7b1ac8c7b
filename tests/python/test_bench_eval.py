"""handflow.bench and handflow.eval: the CLI's reports as dicts."""

import threading

import pytest

import handflow
from conftest import ROOT, write_graph


def test_bench_returns_the_report(tmp_path):
    path = write_graph(tmp_path, """
        graph: py_bench
        nodes:
          - id: src
            type: test_source
            params: { frames: 1000, width: 64, height: 48 }
          - id: grey
            type: to_grey
            inputs: { image: src.image }
        """)
    r = handflow.bench(path, frames=40, warmup=5, threads=1, out_dir=str(tmp_path))
    assert r["graph"] == "py_bench" and r["threads"] == 1
    assert r["frames"] == 40
    nodes = {n["id"]: n for n in r["nodes"]}
    assert nodes["grey"]["calls"] == 45
    assert r["fps"] > 0


def test_bench_raises_node_errors(tmp_path):
    @handflow.node("py_bench_fail", inputs={"image": "Mat"}, outputs={})
    def fail(image):
        raise RuntimeError("no")

    path = write_graph(tmp_path, """
        graph: py_bench_fail
        nodes:
          - id: src
            type: test_source
            params: { frames: 10, width: 8, height: 8 }
          - id: bad
            type: py_bench_fail
            inputs: { image: src.image }
        """)
    with pytest.raises(handflow.NodeError, match="node 'bad'.*frame 0.*RuntimeError: no") as e:
        handflow.bench(path, frames=5, warmup=0, out_dir=str(tmp_path))
    assert (e.value.node, e.value.frame) == ("bad", 0)


def test_eval_of_a_graph_without_evaluation(tmp_path):
    path = write_graph(tmp_path, "graph: no_eval\nnodes:\n  - id: s\n    type: test_source\n")
    with pytest.raises(handflow.GraphError, match="no evaluation for graph 'no_eval'"):
        handflow.eval(path)


def test_eval_returns_the_metrics():
    # As the CLI's test of `handflow eval --quick` (tests/e2e/cli_commands_test.cpp).
    m = handflow.eval(str(ROOT / "graphs/ng2014_stereo_ar.yaml"), quick=True, log=False)
    for k in ("cube_reprojection_error_px.median", "detection_rate.palm_pose",
              "false_hand_rate.no_hand", "pose_rotation_error_deg.median"):
        assert isinstance(m[k], float), k
    assert m["detection_rate.palm_pose"] > 0.9
    assert m["false_hand_rate.no_hand"] == 0.0


def test_the_gil_is_free_while_a_graph_runs(tmp_path):
    path = write_graph(tmp_path, """
        graph: py_gil
        nodes:
          - id: src
            type: test_source
            params: { frames: 1000000, width: 640, height: 480, pattern: noise }
          - id: grey
            type: to_grey
            inputs: { image: src.image }
        """)
    counts = {"bench": 0, "run": 0}
    phase = {"now": None, "stop": False}

    def count():
        while not phase["stop"]:
            if phase["now"]:
                counts[phase["now"]] += 1

    t = threading.Thread(target=count)
    t.start()
    try:
        phase["now"] = "bench"  # the whole run inside one C++ call
        handflow.bench(path, frames=150, warmup=0, threads=1, out_dir=str(tmp_path))
        phase["now"] = "run"  # the loop waits in __next__ for each frame
        for f in handflow.Graph(path).run(frames=150, threads=1, out_dir=str(tmp_path)):
            pass
        phase["now"] = None
    finally:
        phase["stop"] = True
        t.join()
    # Holding the GIL through the run would leave the counting thread at (nearly) nothing.
    assert counts["bench"] > 10000 and counts["run"] > 10000, counts
