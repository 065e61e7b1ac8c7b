"""Python nodes (@handflow.node): in graphs beside parallel C++ nodes, their errors, parameters,
the class form, and the NodeRunner on them."""

import threading

import cv2
import numpy as np
import pytest

import handflow
from conftest import read_jsonl, write_graph


@handflow.node("py_test_invert", inputs={"image": "Mat"}, outputs={"image": "Mat"},
               params={"level": {"default": 255, "min": 0, "max": 255, "doc": "what to subtract from"}})
def invert(image, level):
    """Inverts an image (level - value)."""
    return (level - image.astype(np.int32)).clip(0, 255).astype(np.uint8)


CALLS = []


@handflow.node("py_test_record", inputs={"grey": "Mat", "blurred": "Mat"},
               outputs={"diff": "Mat", "mean": "double"})
class Record:
    """Records the frames it sees, the thread it ran on and whether it held the GIL."""

    def open(self):
        self.frames = []

    def process(self, grey, blurred):
        CALLS.append((threading.get_ident(), grey.shape))
        return {"diff": cv2.absdiff(grey, blurred), "mean": float(grey.mean())}


@handflow.node("py_test_fail_on", inputs={"image": "Mat"}, outputs={"image": "Mat"},
               params={"frame": 3})
class FailOn:
    def open(self, frame):
        self.fail_at, self.n = frame, 0

    def process(self, image):
        if self.n == self.fail_at:
            raise ValueError(f"refusing frame {self.n}")
        self.n += 1
        return image


def graph_with(tmp_path, body, frames=8):
    return handflow.Graph(write_graph(tmp_path, f"""
        graph: py_nodes
        scheduler: {{ threads: 2, max_in_flight: 4 }}
        nodes:
          - id: src
            type: test_source
            params: {{ frames: {frames}, width: 320, height: 240, pattern: noise, seed: 5 }}
        """ + body))


def test_python_node_beside_parallel_cpp_nodes_under_two_threads(tmp_path):
    CALLS.clear()
    g = graph_with(tmp_path, """
          - id: grey
            type: to_grey
            inputs: { image: src.image }
          - id: blur
            type: denoise
            inputs: { image: src.image }
            params: { method: median, ksize: 5 }
          - id: blur_grey
            type: to_grey
            inputs: { image: blur.image }
          - id: record
            type: py_test_record
            inputs: { grey: grey.image, blurred: blur_grey.image }
          - id: inverted
            type: py_test_invert
            inputs: { image: grey.image }
            params: { level: 200 }
          - id: means
            type: jsonl_writer
            inputs: { in: record.mean }
            params: { path: means.jsonl }
        """, frames=12)
    run = g.run(threads=2, out_dir=str(tmp_path),
                tap=["grey.image", "blur_grey.image", "record.diff", "record.mean",
                     "inverted.image"])
    frames = list(run)
    assert [f["frame"] for f in frames] == list(range(12))
    for f in frames:
        np.testing.assert_array_equal(f["record.diff"],
                                      cv2.absdiff(f["grey.image"], f["blur_grey.image"]))
        assert f["record.mean"] == pytest.approx(f["grey.image"].mean())
        direct = (200 - f["grey.image"].astype(np.int32)).clip(0, 255).astype(np.uint8)
        np.testing.assert_array_equal(f["inverted.image"], direct)
    assert len(CALLS) == 12
    assert [line["value"] for line in read_jsonl(tmp_path / "means.jsonl")] == \
        [f["record.mean"] for f in frames]
    report = run.report
    assert report["threads"] == 2
    assert {n["id"]: n["calls"] for n in report["nodes"]}["record"] == 12


def test_python_node_error_names_the_node_and_frame_and_closes(tmp_path):
    g = graph_with(tmp_path, """
          - id: picky
            type: py_test_fail_on
            inputs: { image: src.image }
            params: { frame: 4 }
          - id: log
            type: jsonl_writer
            inputs: { in: picky.image }
            params: { path: log.jsonl }
        """, frames=50)
    got = []
    with pytest.raises(handflow.NodeError) as e:
        for f in g.run(out_dir=str(tmp_path), tap=["picky.image"]):
            got.append(f["frame"])
    assert e.value.node == "picky" and e.value.frame == 4
    assert "node 'picky' (py_test_fail_on) failed on frame 4: ValueError: refusing frame 4" in str(e.value)
    assert "test_python_nodes.py" in str(e.value)  # where it was raised
    assert isinstance(e.value.__cause__, ValueError)
    assert got == [0, 1, 2, 3]  # the frames before the error were delivered
    lines = read_jsonl(tmp_path / "log.jsonl")  # the writer was closed: renamed into place
    assert [line["frame"] for line in lines] == [0, 1, 2, 3]


def test_python_node_output_of_the_wrong_type_is_a_node_error(tmp_path):
    @handflow.node("py_test_wrong_output", inputs={"image": "Mat"}, outputs={"n": "int"})
    def wrong(image):
        return "seven"

    g = graph_with(tmp_path, """
          - id: w
            type: py_test_wrong_output
            inputs: { image: src.image }
        """)
    with pytest.raises(handflow.NodeError, match="output 'n'.*int.*got str") as e:
        list(g.run(out_dir=str(tmp_path)))
    assert (e.value.node, e.value.frame) == ("w", 0)


def test_python_node_params_are_validated_like_cpp_ones(tmp_path):
    g = graph_with(tmp_path, """
          - id: inv
            type: py_test_invert
            inputs: { image: src.image }
            params: { level: 300 }
        """)
    with pytest.raises(handflow.GraphError, match="level") as e:
        g.validate()
    assert e.value.line == 11
    entry = {n["name"]: n for n in handflow.nodes()}["py_test_invert"]
    assert entry["stage"] == "python" and entry["summary"].startswith("Inverts")
    assert entry["params"][0]["max"] == 255


def test_python_node_in_a_node_runner():
    r = handflow.NodeRunner("type: py_test_invert\nparams: { level: 100 }")
    img = np.arange(256, dtype=np.uint8).reshape(16, 16)
    r.set("image", img)
    out = r.step()["image"]
    np.testing.assert_array_equal(out, (100 - img.astype(np.int32)).clip(0, 255))


def test_pass_through_node_returns_the_same_packet():
    @handflow.node("py_test_pass", inputs={"image": "Mat"}, outputs={"image": "Mat"})
    def passthrough(image):
        return image

    r = handflow.NodeRunner("type: py_test_pass")
    img = np.zeros((4, 5, 3), np.uint8)
    r.set("image", img)
    first = r.step()["image"]
    r.set("image", first)  # an array handed out by handflow goes back without a copy
    second = r.step()["image"]
    assert np.shares_memory(first, second)


def test_bad_definitions_are_refused():
    with pytest.raises(ValueError, match="outputs are Mat, bool, int, double or string"):
        handflow.node("py_test_bad1", inputs={"x": "Mat"}, outputs={"y": "HandSeed"})(lambda x: x)
    with pytest.raises(ValueError, match="unknown type"):
        handflow.node("py_test_bad2", inputs={"x": "Matt"}, outputs={"y": "Mat"})(lambda x: x)
    with pytest.raises(ValueError, match="exists already"):
        handflow.node("to_grey", inputs={"x": "Mat"}, outputs={"y": "Mat"})(lambda x: x)
    with pytest.raises(TypeError, match="no process"):
        handflow.node("py_test_bad3", inputs={"x": "Mat"}, outputs={"y": "Mat"})(type("C", (), {}))
    with pytest.raises(ValueError, match="both an input and a parameter"):
        handflow.node("py_test_bad4", inputs={"x": "Mat"}, outputs={"y": "Mat"},
                      params={"x": 1})(lambda x: x)


def test_redefining_with_the_same_ports_replaces_the_function():
    for k in (1, 2):
        @handflow.node("py_test_redefined", inputs={"v": "int"}, outputs={"v": "int"})
        def add(v, k=k):
            return v + k

    r = handflow.NodeRunner("type: py_test_redefined")
    r.set("v", 40)
    assert r.step() == {"v": 42}
    with pytest.raises(ValueError, match="other ports"):
        handflow.node("py_test_redefined", inputs={"v": "int"}, outputs={"w": "int"})(add)
