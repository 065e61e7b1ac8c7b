// Packets <-> Python values, for the handflow module.
//
// To Python: an image (cv::Mat) becomes a read-only numpy array over the packet's own pixels; the
// array's base is a capsule holding a copy of the packet, so the pixels live as long as the
// array (or any view of it). Every other type becomes its JSON form as Python objects: the
// "value" of Packet::to_json(), which is what jsonl_writer writes. An empty packet is None.
//
// From Python (NodeRunner.set, a Python node's outputs): numpy arrays become images (copied,
// except an array this module handed out, whose packet is reused), bool/int/float/str the
// scalar types; other port types have no reader from Python and are refused.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <string>

#include "core/packet.hpp"

namespace hf::py_api {

namespace py = pybind11;

py::object to_python(const Packet& p);
py::object json_to_python(const nlohmann::json& j);

// `value` as a packet for a port of `type` ("Mat", "bool", "int", "double", "string" or "any",
// which picks by the value). None gives an empty packet. Throws py::type_error naming `what`.
Packet from_python(const py::handle& value, const std::string& type, const Timestamp& ts,
                   const std::string& what);

// A numpy scalar (np.int64(3), np.float32(0.5), np.bool_(True)) as the Python scalar it holds;
// anything else as it is.
py::object plain_scalar(const py::handle& v);

// Whether a port of this type can be fed from Python.
bool settable_from_python(const std::string& type);

}  // namespace hf::py_api
