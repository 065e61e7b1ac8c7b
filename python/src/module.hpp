// The pieces of the handflow Python module (python/src/*.cpp) and what they share.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "core/graph_config.hpp"
#include "core/scheduler.hpp"

namespace hf::py_api {

namespace py = pybind11;

// handflow.Graph, handflow.bench, handflow.eval, handflow.nodes and the exception types.
void bind_graph(py::module_& m);
// The iterator Graph.run returns.
void bind_run(py::module_& m);
// handflow.NodeRunner.
void bind_node_runner(py::module_& m);
// handflow._register_node, behind the @handflow.node decorator (python/handflow/__init__.py).
void bind_python_nodes(py::module_& m);

// Raises handflow.NodeError(message, node, frame) from `cause` (a Python exception or None).
[[noreturn]] void raise_node_error(const std::string& message, const std::string& node,
                                   int64_t frame, py::object cause = py::none());
// The exception a Python node raised last, or None (for any other node).
py::object python_error_of(Node* node);

// Starts a run of `config` (`valid` is it validated) that hands the `taps` ("node.port") of
// every frame to Python; see run.cpp.
py::object start_run(const GraphConfig& config, const ValidGraph& valid, RunOptions options,
                     const std::vector<std::string>& taps);

}  // namespace hf::py_api
