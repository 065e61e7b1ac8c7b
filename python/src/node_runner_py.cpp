// handflow.NodeRunner: one node outside a graph, as hf::NodeRunner (core/node_runner.hpp) runs it
// in the C++ tests. Inputs are set from Python values (convert.hpp), step() returns the outputs
// as Graph.run yields tapped ones: images as read-only numpy views, other types as their JSON
// form. A node's error raises handflow.NodeError naming the node and the frame.
#include <optional>

#include "core/node_runner.hpp"
#include "python/src/convert.hpp"
#include "python/src/module.hpp"

namespace hf::py_api {
namespace {

class PyNodeRunner {
 public:
  PyNodeRunner(const std::string& yaml, std::optional<std::string> out_dir)
      : runner_(std::make_unique<NodeRunner>(yaml)) {
    if (out_dir) runner_->set_out_dir(*out_dir);
  }

  void set(const std::string& port, const py::object& value) {
    const NodeSpec& s = runner_->spec();
    const int i = s.input_index(port);
    if (i < 0) throw py::key_error(no_port("input", port, s.inputs));
    const std::string what = "NodeRunner.set('" + port + "') on " + s.name;
    runner_->set(port, from_python(value, s.inputs[i].type, Timestamp{}, what));
  }

  py::object step() {
    bool more = true;
    guarded([&] { more = runner_->step(); });
    return more ? outputs() : py::none();
  }
  py::object step_flush() {
    guarded([&] { runner_->step_flush(); });
    return outputs();
  }
  void reset() {
    guarded([&] { runner_->reset(); });
  }
  void close() {
    guarded([&] { runner_->close(); });
  }
  py::object output(const std::string& port) const {
    const NodeSpec& s = runner_->spec();
    if (s.output_index(port) < 0) throw py::key_error(no_port("output", port, s.outputs));
    return to_python(runner_->output(port));
  }
  const NodeRunner& runner() const { return *runner_; }
  NodeRunner& runner() { return *runner_; }

 private:
  static std::string no_port(const char* kind, const std::string& port,
                             const std::vector<PortSpec>& ports) {
    std::string known;
    for (const auto& p : ports) known += (known.empty() ? "" : ", ") + p.name;
    return std::string("no ") + kind + " '" + port + "'; its " + kind +
           "s are: " + (known.empty() ? "none" : known);
  }
  py::object outputs() const {
    py::dict d;
    for (const PortSpec& p : runner_->spec().outputs)
      d[py::str(p.name)] = to_python(runner_->output(p.name));
    return d;
  }
  // Runs a node call without the GIL (a Python node takes it itself) and reports its failure as
  // the scheduler does: "node 'id' (type) failed on frame F: ...".
  template <class F>
  void guarded(F&& f) {
    std::string error;
    {
      py::gil_scoped_release nogil;
      try {
        f();
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    if (error.empty()) return;
    const std::string id = runner_->spec().name;
    raise_node_error("node '" + id + "' (" + runner_->spec().name + ") failed on frame " +
                         std::to_string(runner_->frame()) + ": " + error,
                     id, runner_->frame(), python_error_of(&runner_->node()));
  }

  std::unique_ptr<NodeRunner> runner_;
};

}  // namespace

void bind_node_runner(py::module_& m) {
  py::class_<PyNodeRunner>(m, "NodeRunner",
                           "One node outside a graph, frame by frame (core/node_runner.hpp).")
      .def(py::init<const std::string&, std::optional<std::string>>(), py::arg("yaml"),
           py::arg("out_dir") = py::none(),
           "`yaml`: one node entry, e.g. \"type: skin_mask\\nparams: {cr_min: 135}\".")
      .def("set", &PyNodeRunner::set, py::arg("port"), py::arg("value"),
           "The input of the next frame (a numpy array for an image, a bool, int, float or str; "
           "None for empty). Inputs not set are empty.")
      .def("step", &PyNodeRunner::step,
           "Runs one frame; returns its outputs as a dict (None when a source ended).")
      .def("step_flush", &PyNodeRunner::step_flush,
           "Runs the flush frame after the last one, as the scheduler does; returns the outputs.")
      .def("output", &PyNodeRunner::output, py::arg("port"), "One output of the last frame.")
      .def("reset", &PyNodeRunner::reset, "Node reset(); the frame count starts again at 0.")
      .def("close", &PyNodeRunner::close, "Closes the node (flushes its files).")
      .def(
          "set_media_time", [](PyNodeRunner& r, double s) { r.runner().set_media_time(s); },
          py::arg("seconds"), "Media time of the next frame (default frame / 30).")
      .def_property_readonly("frame", [](const PyNodeRunner& r) { return r.runner().frame(); })
      .def_property_readonly("out_dir",
                             [](const PyNodeRunner& r) { return r.runner().out_dir().string(); })
      .def_property_readonly("type", [](const PyNodeRunner& r) { return r.runner().spec().name; });
}

}  // namespace hf::py_api
