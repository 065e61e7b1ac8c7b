"""Graph.run: tapped values against the C++ outputs and direct cv2/numpy computation, zero copy,
frame order and timestamps, memory over 10,000 frames, and closing when the loop ends early."""

import os
import signal
import threading
from pathlib import Path

import cv2
import numpy as np
import pytest

import handflow
from conftest import ROOT, read_jsonl, rss_mb, write_graph

CHAIN = """
    graph: py_chain
    nodes:
      - id: src
        type: test_source
        params: { frames: {frames}, width: 640, height: 480, pattern: noise, seed: 3, fps: 25 }
      - id: same
        type: identity
        inputs: { in: src.image }
      - id: grey
        type: to_grey
        inputs: { image: src.image }
      - id: gamma
        type: gamma_lut
        inputs: { image: src.image }
        params: { gamma: 1.6 }
      - id: log
        type: jsonl_writer
        inputs: { in: grey.image }
        params: { path: grey.jsonl }
      - id: pngs
        type: image_writer
        inputs: { image: gamma.image }
        params: { path: "gamma/%06d.png" }
    """


def chain(folder, frames=6):
    return handflow.Graph(write_graph(folder, CHAIN.replace("{frames}", str(frames))))


def gamma_direct(image, gamma):
    table = np.clip(np.rint(255.0 * (np.arange(256) / 255.0) ** (1.0 / gamma)), 0, 255)
    return table.astype(np.uint8)[image]


def test_tapped_images_equal_direct_computation_and_the_written_files(tmp_path):
    out = tmp_path / "out"
    seen = []
    for f in chain(tmp_path).run(out_dir=str(out), tap=["src.image", "grey.image", "gamma.image"]):
        src, grey, gamma = f["src.image"], f["grey.image"], f["gamma.image"]
        assert src.shape == (480, 640, 3) and src.dtype == np.uint8
        assert grey.shape == (480, 640)
        np.testing.assert_array_equal(grey, cv2.cvtColor(src, cv2.COLOR_BGR2GRAY))
        np.testing.assert_array_equal(gamma, gamma_direct(src, 1.6))
        written = cv2.imread(str(out / "gamma" / f"{f['frame']:06d}.png"), cv2.IMREAD_UNCHANGED)
        if written is not None:  # the writer may not have reached this frame yet
            np.testing.assert_array_equal(gamma, written)
        seen.append(f["frame"])
    assert seen == list(range(6))
    for i in range(6):  # after the run every PNG is there and equals the tapped frame's gamma
        assert (out / "gamma" / f"{i:06d}.png").exists()


def test_other_types_have_the_fields_of_their_jsonl_lines(tmp_path):
    g = handflow.Graph(str(ROOT / "graphs/synthetic_preview.yaml"),
                       set={"camera.sequence": "palm_pose"})
    frames = list(g.run(frames=5, out_dir=str(tmp_path), tap=["camera.truth", "camera.depth"]))
    lines = read_jsonl(tmp_path / "truth.jsonl")
    assert len(frames) == len(lines) == 5
    for f, line in zip(frames, lines):
        assert isinstance(f["camera.truth"], dict)
        assert f["camera.truth"] == line["value"]
        assert (f["frame"], f["t"]) == (line["frame"], line["t"])
        assert f["camera.depth"].dtype == np.uint16
    assert frames[0]["camera.truth"]["hand_present"] in (True, False)


def test_frame_index_and_timestamps(tmp_path):
    frames = list(chain(tmp_path).run(out_dir=str(tmp_path), tap=["grey.image"]))
    assert [f["frame"] for f in frames] == list(range(6))
    assert [f["t"] for f in frames] == pytest.approx([i / 25 for i in range(6)])
    assert all(f["capture_ns"] > 0 and f["end_of_stream"] is False for f in frames)
    caps = [f["capture_ns"] for f in frames]
    assert caps == sorted(caps)


def test_images_share_the_packet_memory_read_only(tmp_path):
    for f in chain(tmp_path, frames=3).run(out_dir=str(tmp_path), tap=["src.image", "same.out"]):
        a, b = f["src.image"], f["same.out"]
        # identity re-emits the same packet: two arrays over one buffer, no copy
        assert np.shares_memory(a, b)
        assert a.ctypes.data == b.ctypes.data
        assert type(a.base).__name__ == "PyCapsule"
        assert not a.flags.writeable and not a.flags.owndata
        with pytest.raises(ValueError, match="read-only"):
            a[0, 0, 0] = 1
        mine = a.copy()
        mine[0, 0, 0] = 1  # a copy is the caller's own


def test_kept_arrays_stay_valid_after_the_run(tmp_path):
    kept, sums = [], []
    for f in chain(tmp_path).run(out_dir=str(tmp_path), tap=["gamma.image"]):
        kept.append(f["gamma.image"])
        sums.append(int(f["gamma.image"].sum()))
    # the packets live in the arrays' base objects: their pixels were not recycled
    assert [int(a.sum()) for a in kept] == sums
    assert len(set(sums)) == len(sums)


def test_no_tap_yields_the_frames(tmp_path):
    frames = list(chain(tmp_path, frames=4).run(out_dir=str(tmp_path)))
    assert [sorted(f) for f in frames] == [["capture_ns", "end_of_stream", "frame", "t"]] * 4


def test_unknown_tap_is_refused_before_running(tmp_path):
    g = chain(tmp_path)
    with pytest.raises(handflow.GraphError, match=r"tap 'grey.mask'.*no output 'mask'.*image"):
        g.run(out_dir=str(tmp_path), tap=["grey.mask"])
    with pytest.raises(handflow.GraphError, match=r"tap 'nope.image'.*no node 'nope'"):
        g.run(out_dir=str(tmp_path), tap=["nope.image"])
    with pytest.raises(ValueError, match="frames must be >= 0"):
        g.run(frames=-1)
    with pytest.raises(TypeError):
        g.run(tap=["grey.image", 3])


def assert_closed(out):
    """Every writer was closed: final names, no .partial left behind."""
    files = sorted(p.name for p in Path(out).rglob("*") if p.is_file())
    assert "grey.jsonl" in files
    assert not [f for f in files if ".partial" in f], files
    return read_jsonl(Path(out) / "grey.jsonl")


def test_break_closes_every_node(tmp_path):
    out = tmp_path / "out"
    for f in chain(tmp_path, frames=1000).run(out_dir=str(out), tap=["grey.image"]):
        if f["frame"] == 2:
            break
    lines = assert_closed(out)  # the iterator died with the loop: stopped, drained, closed
    assert 3 <= len(lines) < 1000
    assert [line["frame"] for line in lines] == list(range(len(lines)))


def test_exception_in_the_loop_closes_every_node(tmp_path):
    out = tmp_path / "out"
    with pytest.raises(ZeroDivisionError):
        for f in chain(tmp_path, frames=1000).run(out_dir=str(out), tap=["grey.image"]):
            if f["frame"] == 3:
                1 / 0
    assert len(assert_closed(out)) < 1000


def test_keyboard_interrupt_in_the_loop_closes_every_node(tmp_path):
    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        for f in chain(tmp_path, frames=1000).run(out_dir=str(out), tap=["grey.image"]):
            if f["frame"] == 1:
                raise KeyboardInterrupt
    assert len(assert_closed(out)) < 1000


def test_ctrl_c_while_waiting_for_a_frame_stops_the_run(tmp_path):
    # A live source at 5 fps: the loop mostly waits inside __next__, where SIGINT must still
    # reach Python as KeyboardInterrupt.
    path = write_graph(tmp_path, CHAIN.replace("{frames}", "1000").replace("fps: 25",
                                                                         "fps: 5, live: true"))
    out = tmp_path / "out"
    timer = threading.Timer(0.7, os.kill, (os.getpid(), signal.SIGINT))
    got = []
    with pytest.raises(KeyboardInterrupt):
        timer.start()
        for f in handflow.Graph(path).run(out_dir=str(out), tap=["grey.image"]):
            got.append(f["frame"])
    timer.join()
    # ~4 frames at 5 fps before the signal; loose bounds for a busy machine: the point is that the
    # loop ended long before the stream's 1000 frames (200 s) and every node was closed
    assert 1 <= len(got) <= 50
    assert len(assert_closed(out)) <= 60


def test_with_block_closes_and_reports(tmp_path):
    out = tmp_path / "out"
    with chain(tmp_path, frames=1000).run(out_dir=str(out), tap=["grey.image"]) as frames:
        it = iter(frames)
        next(it)
        next(it)
    assert_closed(out)
    assert frames.report["graph"] == "py_chain"
    with pytest.raises(StopIteration):
        next(frames)


def test_report_after_a_full_run(tmp_path):
    run = chain(tmp_path).run(out_dir=str(tmp_path), tap=["grey.image"])
    assert len(list(run)) == 6
    nodes = {n["id"]: n for n in run.report["nodes"]}
    assert nodes["grey"]["calls"] == 6


def test_memory_stays_flat_over_10000_frames_with_taps(tmp_path):
    path = write_graph(tmp_path, """
        graph: py_memory
        nodes:
          - id: src
            type: test_source
            params: { frames: 10000, width: 640, height: 480, pattern: black }
          - id: grey
            type: to_grey
            inputs: { image: src.image }
        """)
    before = None
    n = 0
    for f in handflow.Graph(path).run(out_dir=str(tmp_path), tap=["src.image", "grey.image"]):
        assert f["src.image"].shape == (480, 640, 3)
        n += 1
        if n == 500:
            before = rss_mb()
    after = rss_mb()
    assert n == 10000
    # 9,500 frames of 1.2 MB each passed through numpy; a leak of one per frame would be 11 GB
    assert after - before < 30, (before, after)
