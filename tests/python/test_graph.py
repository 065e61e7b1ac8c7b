"""handflow.Graph: loading, overrides, validation errors with their location, nodes/edges/DOT,
and the catalogue."""

import numpy as np
import pytest

import handflow
from conftest import ROOT, write_graph

PREVIEW = str(ROOT / "graphs/synthetic_preview.yaml")


def test_nodes_edges_and_dot_describe_the_graph():
    g = handflow.Graph(PREVIEW, set={"camera.sequence": "palm_pose"})
    g.validate()
    assert g.name == "synthetic_preview"
    by_id = {n["id"]: n for n in g.nodes}
    assert list(by_id) == ["camera", "video", "depth", "truth"]
    assert by_id["camera"]["type"] == "synthetic_rgbd"
    assert by_id["camera"]["params"]["sequence"] == "palm_pose"  # the override, not the file's
    assert by_id["camera"]["outputs"]["color"] == "Mat"
    assert by_id["video"]["inputs"] == {"image": "camera.color"}
    edges = {(e["from"], e["to"]) for e in g.edges}
    assert edges == {("camera.color", "video.image"), ("camera.depth", "depth.image"),
                     ("camera.truth", "truth.in")}
    dot = g.to_dot()
    assert dot.startswith('digraph "synthetic_preview"') and '"camera"' in dot


def test_feedback_edges_are_marked_prev():
    g = handflow.Graph(str(ROOT / "graphs/lack2014_hand_pose.yaml"))
    prev = [e for e in g.edges if e["prev"]]
    assert prev, "the Lack graph feeds the palm centre back"
    assert all(e["to"].split(".")[0] in {n["id"] for n in g.nodes} for e in prev)
    assert any(v and v.endswith("@prev") for n in g.nodes for v in n["inputs"].values())


def test_validate_reports_file_line_and_column(graph_dir):
    path = write_graph(graph_dir, """
        graph: broken
        nodes:
          - id: src
            type: test_source
            params: { frames: 3 }
          - id: grey
            type: to_grey
            inputs: { image: src.colour }
        """)
    g = handflow.Graph(path)  # parses; the port is checked by validate()
    with pytest.raises(handflow.GraphError) as e:
        g.validate()
    assert (e.value.file, e.value.line) == (path, 8)
    assert e.value.col > 1
    assert e.value.location == f"{path}:8:{e.value.col}"
    assert str(e.value).startswith(e.value.location + ": ")
    assert "colour" in str(e.value)
    assert isinstance(e.value, ValueError)


def test_yaml_errors_raise_from_the_constructor(graph_dir):
    path = write_graph(graph_dir, "graph: x\nnodes: [\n")
    with pytest.raises(handflow.GraphError) as e:
        handflow.Graph(path)
    assert e.value.file == path and e.value.line is not None


def test_unknown_type_names_the_closest(graph_dir):
    path = write_graph(graph_dir, """
        graph: typo
        nodes:
          - id: src
            type: test_sorce
        """)
    with pytest.raises(handflow.GraphError, match="test_source") as e:
        handflow.Graph(path).validate()
    assert (e.value.line, e.value.col) == (4, 11)


def test_missing_graph_file():
    with pytest.raises(FileNotFoundError) as e:
        handflow.Graph("graphs/no_such_graph.yaml")
    assert e.value.filename == "graphs/no_such_graph.yaml"


def test_set_checks_python_types_against_the_parameter():
    with pytest.raises(TypeError, match=r"set\['camera.seed'\].*'seed' of node 'camera'.*an int"):
        handflow.Graph(PREVIEW, set={"camera.seed": "three"})
    with pytest.raises(TypeError, match="is an int, got bool True"):
        handflow.Graph(PREVIEW, set={"depth.every": True})  # bool is not an int here
    with pytest.raises(TypeError, match="expected a bool, int, float, str or list"):
        handflow.Graph(PREVIEW, set={"camera.nonexistent": {"a": 1}})
    handflow.Graph(PREVIEW, set={"camera.seed": 3, "depth.every": 5}).validate()
    g = handflow.Graph(PREVIEW, set={"camera.seed": np.int64(4), "camera.fps": np.float32(25)})
    params = {n["id"]: n for n in g.nodes}["camera"]["params"]
    assert (params["seed"], params["fps"]) == (4, 25.0)  # numpy scalars count as their values


def test_set_and_swap_errors_name_the_override():
    with pytest.raises(handflow.GraphError, match="--set nosuch.fps=30.*no node 'nosuch'"):
        handflow.Graph(PREVIEW, set={"nosuch.fps": 30})
    with pytest.raises(handflow.GraphError, match="unknown parameter 'fpz'"):
        handflow.Graph(PREVIEW, set={"camera.fpz": 30}).validate()
    with pytest.raises(handflow.GraphError, match="unknown node type 'synthetic_rgb'.*did you mean"):
        handflow.Graph(PREVIEW, swap={"camera": "synthetic_rgb"})
    with pytest.raises(TypeError, match="swap"):
        handflow.Graph(PREVIEW, swap={"camera": 3})


def test_set_out_of_range_is_a_graph_error():
    with pytest.raises(handflow.GraphError, match="seed") as e:
        handflow.Graph(PREVIEW, set={"camera.seed": -5}).validate()
    assert e.value.file is None  # an override has no file location


def test_catalogue_lists_every_node():
    cat = {n["name"]: n for n in handflow.nodes()}
    assert "skin_mask" in cat and "to_grey" in cat
    assert [p["name"] for p in cat["to_grey"]["inputs"]] == ["image"]
    assert cat["to_grey"]["concurrency"] == "parallel"
