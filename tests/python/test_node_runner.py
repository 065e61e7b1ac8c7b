"""handflow.NodeRunner: one C++ node from Python against the direct cv2/numpy computation, and
its errors."""

import cv2
import numpy as np
import pytest

import handflow


def noise(shape, seed):
    return np.random.default_rng(seed).integers(0, 256, shape, dtype=np.uint8)


def test_to_grey_equals_cv2_on_odd_sizes():
    r = handflow.NodeRunner("type: to_grey")
    for shape in [(480, 640, 3), (7, 13, 3), (1, 1, 3)]:
        img = noise(shape, sum(shape))
        r.set("image", img)
        out = r.step()
        np.testing.assert_array_equal(out["image"], cv2.cvtColor(img, cv2.COLOR_BGR2GRAY))
    assert r.frame == 3


def test_gamma_lut_equals_the_formula_frame_by_frame():
    r = handflow.NodeRunner("type: gamma_lut\nparams: { gamma: 2.2 }")
    table = np.clip(np.rint(255.0 * (np.arange(256) / 255.0) ** (1 / 2.2)), 0, 255).astype(np.uint8)
    for seed in range(3):
        img = noise((31, 17, 3), seed)
        r.set("image", img)
        np.testing.assert_array_equal(r.step()["image"], table[img])
        np.testing.assert_array_equal(r.output("image"), table[img])


def test_non_contiguous_input_is_read_correctly():
    r = handflow.NodeRunner("type: to_grey")
    big = noise((40, 60, 3), 9)
    view = big[5:25:2, 10:50:3]  # strided: the runner copies it into an image
    r.set("image", view)
    np.testing.assert_array_equal(r.step()["image"],
                                  cv2.cvtColor(np.ascontiguousarray(view), cv2.COLOR_BGR2GRAY))


def test_source_steps_until_its_stream_ends():
    r = handflow.NodeRunner("type: test_source\nparams: { frames: 2, width: 8, height: 4 }")
    assert r.step()["image"].shape == (4, 8, 3)
    assert r.step() is not None
    assert r.step() is None  # end of stream
    r.reset()
    assert r.frame == 0 and r.step() is not None


def test_empty_input_is_a_node_error_with_the_frame():
    r = handflow.NodeRunner("type: to_grey")
    r.set("image", noise((4, 4, 3), 1))
    r.step()
    with pytest.raises(handflow.NodeError, match="failed on frame 1: input 'image' is empty") as e:
        r.step()  # nothing set for frame 1
    assert e.value.frame == 1


def test_bad_input_is_refused_with_the_port():
    r = handflow.NodeRunner("type: to_grey")
    with pytest.raises(KeyError, match="no input 'img'; its inputs are: image"):
        r.set("img", noise((4, 4, 3), 1))
    with pytest.raises(TypeError, match=r"set\('image'\).*numpy array.*got str"):
        r.set("image", "not an image")
    with pytest.raises(TypeError, match="bool mask"):
        r.set("image", np.zeros((4, 4), bool))
    with pytest.raises(KeyError, match="no output 'mask'"):
        r.output("mask")
    with pytest.raises(handflow.GraphError, match="unknown node type 'to_gray'.*to_grey"):
        handflow.NodeRunner("type: to_gray")
    with pytest.raises(handflow.GraphError, match="gamma"):
        handflow.NodeRunner("type: gamma_lut\nparams: { gamma: 100 }")


def test_image_dtypes_round_trip():
    r = handflow.NodeRunner("type: identity")
    for dtype in [np.uint8, np.int8, np.uint16, np.int16, np.int32, np.float32, np.float64]:
        img = (np.arange(24).reshape(2, 3, 4) % 100).astype(dtype)
        r.set("in", img)
        out = r.step()["out"]
        assert out.dtype == dtype and out.shape == img.shape
        np.testing.assert_array_equal(out, img)
    r.set("in", 7)
    assert r.step() == {"out": 7}
    r.set("in", None)
    assert r.step() == {"out": None}
