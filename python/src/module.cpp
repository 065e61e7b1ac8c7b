// The handflow Python module (_handflow; python/handflow/__init__.py re-exports it): Graph,
// bench, eval, nodes, and the translation of the engine's errors into handflow.GraphError
// (a graph or argument problem, with file, line and col) and handflow.NodeError (a node failed
// while running, with node and frame).

#include <filesystem>
#include <iostream>
#include <optional>
#include <regex>

#include "core/catalogue.hpp"
#include "core/cli.hpp"
#include "core/plugin.hpp"
#include "nodes/eval/evaluator.hpp"
#include "python/src/convert.hpp"
#include "python/src/module.hpp"

namespace hf::py_api {
namespace {

py::object api(const char* name) {
  return py::module_::import("handflow").attr(name);
}

// "graphs/x.yaml:12:5: unknown port" -> GraphError(message, file, line, col).
void set_graph_error(const std::string& what) {
  static const std::regex located(R"(^([^\n]*?):(\d+):(\d+): )");
  std::smatch m;
  py::object file = py::none(), line = py::none(), col = py::none();
  if (std::regex_search(what, m, located)) {
    file = py::str(m[1].str());
    line = py::int_(std::stoll(m[2].str()));
    col = py::int_(std::stoll(m[3].str()));
  }
  py::object cls = api("GraphError");
  py::object e = cls(what, file, line, col);
  PyErr_SetObject(cls.ptr(), e.ptr());
}

std::string type_name_of(const py::handle& v) {
  return py::str(py::type::of(v).attr("__name__"));
}

// A Python value for `--set id.param=` as the YAML text the CLI would take, checked against the
// parameter's kind when the node and parameter exist (else validate() names what is unknown).
std::string set_text(const GraphConfig& g, const std::string& key, const py::handle& value) {
  const std::string what = "set['" + key + "']";
  const py::object v = plain_scalar(value);
  const auto dot = key.find('.');
  const ParamSpec* p = nullptr;
  std::string node_desc;
  if (dot != std::string::npos)
    for (const auto& n : g.nodes)
      if (n.id == key.substr(0, dot))
        if (const NodeSpec* s = Registry::global().find(n.type)) {
          p = s->find_param(key.substr(dot + 1));
          node_desc = "node '" + n.id + "' (" + n.type + ")";
        }
  const bool is_bool = py::isinstance<py::bool_>(v);
  const bool is_int = py::isinstance<py::int_>(v) && !is_bool;
  const bool is_float = py::isinstance<py::float_>(v);
  const bool is_str = py::isinstance<py::str>(v);
  const bool is_list = py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v);
  auto wrong = [&](const char* wanted) {
    throw py::type_error(what + ": parameter '" + p->name + "' of " + node_desc + " is " + wanted +
                         ", got " + type_name_of(v) + " " + std::string(py::repr(v)));
  };
  if (p) {
    switch (p->kind) {
      case ParamKind::boolean:
        if (!is_bool) wrong("a bool");
        break;
      case ParamKind::integer:
        if (!is_int) wrong("an int");
        break;
      case ParamKind::number:
        if (!is_int && !is_float) wrong("a number (int or float)");
        break;
      case ParamKind::string:
        if (!is_str) wrong("a str");
        break;
      case ParamKind::list:
        if (!is_list) wrong("a list of numbers");
        break;
    }
  }
  if (is_bool) return v.cast<bool>() ? "true" : "false";
  if (is_int || is_float) return py::repr(v);
  if (is_str) return v.cast<std::string>();
  if (is_list) {
    std::string s = "[";
    for (const auto& item : v) {
      const py::object e = plain_scalar(item);
      if (py::isinstance<py::bool_>(e) ||
          !(py::isinstance<py::int_>(e) || py::isinstance<py::float_>(e)))
        throw py::type_error(what + ": a list value holds numbers only, got " + type_name_of(e) +
                             " " + std::string(py::repr(e)));
      s += (s.size() > 1 ? ", " : "") + std::string(py::repr(e));
    }
    return s + "]";
  }
  throw py::type_error(what + ": expected a bool, int, float, str or list of numbers, got " +
                       type_name_of(v));
}

class Graph {
 public:
  Graph(const std::string& path, const py::dict& set, const py::dict& swap,
        const std::vector<std::string>& plugins)
      : path_(path) {
    if (!std::filesystem::exists(path)) {
      PyErr_SetObject(PyExc_FileNotFoundError,
                      py::make_tuple(ENOENT, "handflow: no graph file", path).ptr());
      throw py::error_already_set();
    }
    load_plugins_from_env();
    for (const auto& p : plugins) load_plugin(p);
    config_ = load_graph_file(path);
    for (const auto& p : config_.plugins) load_plugin(p);
    std::vector<std::string> notes;
    for (const auto& [k, v] : swap) {
      if (!py::isinstance<py::str>(k) || !py::isinstance<py::str>(v))
        throw py::type_error("swap: expected {\"node_id\": \"type\"} of str, got " +
                             std::string(py::repr(k)) + ": " + std::string(py::repr(v)));
      swaps_.push_back(k.cast<std::string>() + "=" + v.cast<std::string>());
      apply_swap(config_, swaps_.back(), &notes);
    }
    for (const auto& [k, v] : set) {
      if (!py::isinstance<py::str>(k))
        throw py::type_error("set: keys are \"node_id.param\" strings, got " +
                             std::string(py::repr(k)));
      const std::string key = k.cast<std::string>();
      sets_.push_back(key + "=" + set_text(config_, key, v));
      apply_set(config_, sets_.back());
    }
    for (const auto& n : notes) PyErr_WarnEx(PyExc_UserWarning, ("handflow: " + n).c_str(), 1);
  }

  const ValidGraph& validate() {
    if (!valid_) valid_ = std::make_unique<ValidGraph>(hf::validate(config_, Registry::global()));
    return *valid_;
  }

  py::list nodes() {
    const ValidGraph& g = validate();
    py::list out;
    for (const ValidNode& n : g.nodes) {
      py::dict d, params, inputs, outputs;
      d["id"] = n.id;
      d["type"] = n.spec->name;
      d["stage"] = n.spec->stage;
      d["concurrency"] = n.spec->concurrency == Concurrency::parallel ? "parallel" : "serial";
      for (size_t i = 0; i < n.params.size(); ++i)
        params[py::str(n.spec->params[i].name)] =
            std::visit([](const auto& x) -> py::object { return py::cast(x); }, n.params[i]);
      for (size_t i = 0; i < n.inputs.size(); ++i)
        inputs[py::str(n.spec->inputs[i].name)] = n.inputs[i].from_node < 0
                                                      ? py::object(py::none())
                                                      : py::object(py::str(source(g, n.inputs[i])));
      for (size_t i = 0; i < n.output_types.size(); ++i)
        outputs[py::str(n.spec->outputs[i].name)] = n.output_types[i];
      d["params"] = params;
      d["inputs"] = inputs;
      d["outputs"] = outputs;
      out.append(d);
    }
    return out;
  }

  py::list edges() {
    const ValidGraph& g = validate();
    py::list out;
    for (const ValidNode& n : g.nodes)
      for (size_t i = 0; i < n.inputs.size(); ++i) {
        const ValidInput& in = n.inputs[i];
        if (in.from_node < 0) continue;
        py::dict e;
        const ValidNode& from = g.nodes[in.from_node];
        e["from"] = from.id + "." + from.spec->outputs[in.from_output].name;
        e["to"] = n.id + "." + n.spec->inputs[i].name;
        e["prev"] = in.prev;
        e["type"] = from.output_types[in.from_output];
        out.append(e);
      }
    return out;
  }

  py::object run(std::optional<int64_t> frames, std::optional<int> threads,
                 std::optional<std::string> out_dir, const std::vector<std::string>& tap) {
    if (frames && *frames < 0) throw py::value_error("run: frames must be >= 0 (or None)");
    if (threads && *threads < 0) throw py::value_error("run: threads must be >= 0 (or None)");
    RunOptions o;
    o.max_frames = frames.value_or(-1);
    o.threads = threads.value_or(-1);
    const ValidGraph& g = validate();
    o.out_dir = out_dir ? *out_dir : default_out_dir(g);
    return start_run(config_, g, std::move(o), tap);
  }

  std::string name() { return config_.name; }
  std::string description() { return config_.description; }
  const std::string& path() const { return path_; }
  // The overrides as the CLI's --set / --swap arguments.
  const std::vector<std::string>& sets() const { return sets_; }
  const std::vector<std::string>& swaps() const { return swaps_; }

 private:
  static std::string source(const ValidGraph& g, const ValidInput& in) {
    const ValidNode& from = g.nodes[in.from_node];
    return from.id + "." + from.spec->outputs[in.from_output].name + (in.prev ? "@prev" : "");
  }

  std::string path_;
  std::vector<std::string> sets_, swaps_;
  GraphConfig config_;
  std::unique_ptr<ValidGraph> valid_;
};

py::object bench(const std::string& path, int64_t frames, int64_t warmup,
                 std::optional<int> threads, const py::dict& set, const py::dict& swap,
                 const std::vector<std::string>& plugins, std::optional<std::string> out_dir) {
  if (frames < 0 || warmup < 0) throw py::value_error("bench: frames and warmup must be >= 0");
  Graph graph(path, set, swap, plugins);
  const ValidGraph& g = graph.validate();
  RunOptions o;
  o.threads = threads.value_or(-1);
  o.max_frames = frames;
  o.warmup = warmup;
  o.out_dir = out_dir ? *out_dir : default_out_dir(g) + "/bench";
  Scheduler sched(g, o);
  RunReport r;
  std::string open_error;
  {
    py::gil_scoped_release nogil;
    try {
      r = sched.run();
    } catch (const std::exception& e) {
      open_error = e.what();
    }
    const std::string close_errors = sched.close();
    if (!close_errors.empty()) r.error += (r.error.empty() ? "" : "\n") + close_errors;
  }
  if (!open_error.empty() || !r.error.empty())
    raise_node_error(open_error.empty() ? r.error : open_error, r.error_node, r.error_frame,
                     python_error_of(sched.node(r.error_node)));
  return json_to_python(r.to_json());
}

py::dict evaluate(const std::string& path, const py::dict& set, const py::dict& swap,
                  const std::vector<std::string>& plugins, std::optional<int> threads, bool quick,
                  bool log) {
  Graph graph(path, set, swap, plugins);  // checks the arguments as Graph() does
  eval::EvalOptions opts;
  opts.graph.graph = path;
  opts.graph.sets = graph.sets();
  opts.graph.swaps = graph.swaps();
  opts.graph.plugins = plugins;
  opts.graph.threads = threads.value_or(-1);
  opts.quick = quick;
  std::ostream quiet(nullptr);
  opts.log = log ? &std::cerr : &quiet;
  const eval::Evaluator* e = eval::find_evaluator(graph.name());
  if (!e)
    throw ConfigError(path, "no evaluation for graph '" + graph.name() +
                                "' (handflow eval lists the graphs that have one)");
  eval::Metrics metrics;
  {
    py::gil_scoped_release nogil;
    metrics = e->run(opts);
  }
  py::dict out;
  for (const auto& [name, m] : metrics) out[py::str(name)] = m.value;
  return out;
}

}  // namespace

void raise_node_error(const std::string& message, const std::string& node, int64_t frame,
                      py::object cause) {
  py::object cls = api("NodeError");
  py::object e = cls(message, node.empty() ? py::object(py::none()) : py::object(py::str(node)),
                     frame < 0 ? py::object(py::none()) : py::object(py::int_(frame)));
  if (!cause.is_none()) PyException_SetCause(e.ptr(), cause.inc_ref().ptr());
  PyErr_SetObject(cls.ptr(), e.ptr());
  throw py::error_already_set();
}

void bind_graph(py::module_& m) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      set_graph_error(e.what());
    }
  });
  py::class_<Graph>(m, "Graph", "A graph file, with --set/--swap style overrides and plugins.")
      .def(py::init<const std::string&, const py::dict&, const py::dict&,
                    const std::vector<std::string>&>(),
           py::arg("path"), py::arg("set") = py::dict(), py::arg("swap") = py::dict(),
           py::arg("plugins") = std::vector<std::string>())
      .def(
          "validate", [](Graph& g) { g.validate(); },
          "Checks the graph; raises GraphError (with file, line, col) on the first problem.")
      .def_property_readonly("nodes", &Graph::nodes)
      .def_property_readonly("edges", &Graph::edges)
      .def_property_readonly("name", &Graph::name)
      .def_property_readonly("description", &Graph::description)
      .def_property_readonly("path", &Graph::path)
      .def(
          "to_dot", [](Graph& g) { return to_dot(g.validate()); }, "Graphviz DOT of the graph.")
      .def("run", &Graph::run, py::arg("frames") = py::none(), py::arg("threads") = py::none(),
           py::arg("out_dir") = py::none(), py::arg("tap") = std::vector<std::string>(),
           "Runs the graph; iterate over the frames (a dict per frame: every tapped "
           "'node.port', and 'frame', 't', 'capture_ns', 'end_of_stream').");
  m.def("bench", &bench, py::arg("path"), py::arg("frames") = 300, py::arg("warmup") = 30,
        py::arg("threads") = py::none(), py::arg("set") = py::dict(), py::arg("swap") = py::dict(),
        py::arg("plugins") = std::vector<std::string>(), py::arg("out_dir") = py::none(),
        "Runs a graph as `handflow bench` does and returns its report as a dict.");
  m.def("eval", &evaluate, py::arg("path"), py::arg("set") = py::dict(),
        py::arg("swap") = py::dict(), py::arg("plugins") = std::vector<std::string>(),
        py::arg("threads") = py::none(), py::arg("quick") = false, py::arg("log") = true,
        "Evaluates a documented system's graph as `handflow eval` does; returns the metrics.");
  m.def(
      "nodes",
      [] {
        load_plugins_from_env();
        return json_to_python(catalogue_json(Registry::global().all()));
      },
      "The node catalogue: one dict per node type (ports, parameters, docs).");
}

}  // namespace hf::py_api

PYBIND11_MODULE(_handflow, m) {
  m.doc() = "handflow's engine (see the handflow package).";
  hf::py_api::bind_graph(m);
  hf::py_api::bind_run(m);
  hf::py_api::bind_node_runner(m);
  hf::py_api::bind_python_nodes(m);
}
