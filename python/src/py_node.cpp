// Python nodes: @handflow.node(...) (python/handflow/__init__.py) calls _register_node with the
// ports, the parameters and a factory; this registers a NodeSpec whose nodes call Python.
// A Python node is serial (one frame at a time, in order) and holds the GIL while it runs; the
// graph's other nodes keep running on the other threads meanwhile. Its exception becomes the
// node's error (RuntimeError "ValueError: ... (at file.py:12 in fn)"), which stops the run as a
// C++ node's error does; the Python exception itself is kept for handflow.NodeError.__cause__.
#include <map>
#include <mutex>

#include "core/registry.hpp"
#include "python/src/convert.hpp"
#include "python/src/module.hpp"

namespace hf::py_api {
namespace {

// The factories, by node type, in a dict of the module: Python owns them, so nothing Python
// outlives the interpreter in a C++ static.
py::dict factories() {
  return py::module_::import("handflow._handflow").attr("_node_factories");
}

ParamValue param_value(const py::handle& value, const std::string& what) {
  const py::object v = plain_scalar(value);
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) return v.cast<int64_t>();
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::vector<double> out;
    for (const auto& e : v) {
      if (py::isinstance<py::bool_>(e) ||
          !(py::isinstance<py::int_>(e) || py::isinstance<py::float_>(e)))
        throw py::type_error(what + ": a list parameter holds numbers only");
      out.push_back(e.cast<double>());
    }
    return out;
  }
  throw py::type_error(what +
                       ": a default must be a bool, int, float, str or list of numbers, got " +
                       std::string(py::str(py::type::of(v).attr("__name__"))));
}

py::object param_to_python(const ParamValue& v) {
  return std::visit([](const auto& x) -> py::object { return py::cast(x); }, v);
}

// "ValueError: boom (at draw.py:12 in draw)".
std::string describe(const py::error_already_set& e) {
  std::string s = py::str(e.type().attr("__name__"));
  const std::string msg = py::str(e.value());
  if (!msg.empty()) s += ": " + msg;
  if (e.trace()) {
    try {
      py::list tb = py::module_::import("traceback").attr("extract_tb")(e.trace());
      if (!tb.empty()) {
        py::object last = tb[tb.size() - 1];
        s += " (at " + std::string(py::str(last.attr("filename"))) + ":" +
             std::string(py::str(last.attr("lineno"))) + " in " +
             std::string(py::str(last.attr("name"))) + ")";
      }
    } catch (const py::error_already_set&) {
    }
  }
  return s;
}

class PyNode final : public Node {
 public:
  PyNode(const NodeSpec* spec, py::object impl) : spec_(spec), impl_(std::move(impl)) {}
  ~PyNode() override {
    py::gil_scoped_acquire gil;
    impl_ = py::object();
    error_ = py::object();
  }
  void open(const NodeEnv& env) override {
    py::gil_scoped_acquire gil;
    call([&] { impl_.attr("open")(env.node_id, env.out_dir.string()); });
  }
  void process(ProcessContext& ctx) override {
    py::gil_scoped_acquire gil;
    py::dict inputs;
    for (size_t i = 0; i < spec_->inputs.size(); ++i)
      inputs[py::str(spec_->inputs[i].name)] = to_python(ctx.input(static_cast<int>(i)));
    py::object r;
    call([&] { r = impl_.attr("process")(inputs); });
    emit(ctx, r);
  }
  void close() override {
    py::gil_scoped_acquire gil;
    call([&] { impl_.attr("close")(); });
  }
  void reset() override {
    py::gil_scoped_acquire gil;
    call([&] { impl_.attr("reset")(); });
  }
  py::object error() const { return error_ ? error_ : py::none(); }

 private:
  template <class F>
  void call(F&& f) {
    try {
      f();
    } catch (py::error_already_set& e) {
      error_ = e.value();
      throw RuntimeError(describe(e));
    }
  }
  // None: every output empty; a dict: port -> value; with one output, the value itself.
  void emit(ProcessContext& ctx, const py::object& r) {
    const auto& outs = spec_->outputs;
    if (r.is_none()) return;
    auto put = [&](const std::string& port, const py::handle& v, const std::string& type) {
      ctx.emit(port, from_python(v, type, ctx.timestamp(), "output '" + port + "'"));
    };
    if (py::isinstance<py::dict>(r)) {
      for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(r)) {
        const std::string port = py::str(k);
        const int o = spec_->output_index(port);
        if (o < 0) {
          std::string known;
          for (const auto& p : outs) known += (known.empty() ? "" : ", ") + p.name;
          throw RuntimeError("returned output '" + port + "', which the node does not declare" +
                             " (its outputs: " + (known.empty() ? "none" : known) + ")");
        }
        put(port, v, outs[o].type);
      }
      return;
    }
    if (outs.size() != 1)
      throw RuntimeError("returned a " + std::string(py::str(py::type::of(r).attr("__name__"))) +
                         "; a node with " + std::to_string(outs.size()) +
                         " outputs returns a dict of them (or None)");
    put(outs[0].name, r, outs[0].type);
  }

  const NodeSpec* spec_;
  py::object impl_;
  py::object error_;
};

// Python node types registered so far and their ports, so that defining one again (a module
// reloaded, a notebook cell run twice) replaces its factory instead of failing.
std::map<std::string, std::string>& signatures() {
  static std::map<std::string, std::string> s;
  return s;
}

std::vector<std::string> known_types() {
  std::vector<std::string> t{"Mat", "bool", "int", "double", "string", "any"};
  for (const NodeSpec* s : Registry::global().all())
    for (const auto* ports : {&s->inputs, &s->outputs})
      for (const PortSpec& p : *ports)
        if (p.type != "any" && std::find(t.begin(), t.end(), p.type) == t.end())
          t.push_back(p.type);
  return t;
}

std::vector<PortSpec> ports(const py::dict& d, bool outputs, const std::string& node) {
  std::vector<PortSpec> out;
  const auto types = known_types();
  for (const auto& [k, v] : d) {
    const std::string name = py::str(k);
    if (!py::isinstance<py::str>(v))
      throw py::type_error("node '" + node + "': the type of port '" + name +
                           "' must be a type name (str), e.g. \"Mat\"");
    const std::string type = v.cast<std::string>();
    const std::string what = "node '" + node + "': " + (outputs ? "output" : "input") + " '" +
                             name + "' of type '" + type + "'";
    if (outputs && (type == "any" || !settable_from_python(type)))
      throw py::value_error(what +
                            ": a Python node's outputs are Mat, bool, int, double or string");
    if (std::find(types.begin(), types.end(), type) == types.end()) {
      std::string list;
      for (const auto& t : types) list += " " + t;
      throw py::value_error(what + ": unknown type; known types:" + list);
    }
    out.push_back({name, type, "", ""});
  }
  return out;
}

void register_node(const std::string& name, const py::dict& inputs, const py::dict& outputs,
                   const py::dict& params, const std::string& summary, py::object factory) {
  NodeSpec spec;
  spec.name = name;
  spec.stage = "python";
  spec.summary = summary.empty() ? "A node written in Python." : summary;
  spec.inputs = ports(inputs, false, name);
  spec.outputs = ports(outputs, true, name);
  if (spec.outputs.empty() && spec.inputs.empty())
    throw py::value_error("node '" + name + "' has neither inputs nor outputs");
  std::string signature;
  for (const auto& [k, v] : params) {
    const std::string pname = py::str(k);
    const std::string what = "node '" + name + "': parameter '" + pname + "'";
    ParamSpec p;
    p.name = pname;
    py::object def = py::reinterpret_borrow<py::object>(v);
    if (py::isinstance<py::dict>(v)) {  // {"default": 5, "doc": ..., "min": 0, "max": 10}
      py::dict d = py::reinterpret_borrow<py::dict>(v);
      if (!d.contains("default")) throw py::value_error(what + ": the dict has no 'default'");
      def = d["default"];
      if (d.contains("doc")) p.doc = py::str(d["doc"]);
      if (d.contains("min")) p.min = d["min"].cast<double>();
      if (d.contains("max")) p.max = d["max"].cast<double>();
      if (d.contains("choices")) p.choices = d["choices"].cast<std::vector<std::string>>();
    }
    p.default_value = param_value(def, what);
    p.kind = static_cast<ParamKind>(p.default_value.index());
    if (const std::string bad = p.check(p.default_value); !bad.empty())
      throw py::value_error(what + ": the default " + bad);
    p.set = [](void*, const ParamValue&) {};  // the values go to Python as a dict, not a struct
    signature += pname + ":" + to_string(p.kind) + ";";
    spec.params.push_back(std::move(p));
  }
  for (const auto* ps : {&spec.inputs, &spec.outputs})
    for (const PortSpec& p : *ps) signature += p.name + "=" + p.type + ";";
  spec.factory = [spec_name = name](const ParamSet& values) -> std::unique_ptr<Node> {
    py::gil_scoped_acquire gil;
    py::dict params;
    const NodeSpec& s = values.spec();
    for (size_t i = 0; i < s.params.size(); ++i)
      params[py::str(s.params[i].name)] = param_to_python(values.values()[i]);
    const NodeSpec* registered = Registry::global().find(spec_name);
    try {
      return std::make_unique<PyNode>(registered, factories()[py::str(spec_name)](params));
    } catch (py::error_already_set& e) {
      throw RuntimeError(describe(e));
    }
  };
  if (auto it = signatures().find(name); it != signatures().end()) {
    if (it->second != signature)
      throw py::value_error("node type '" + name +
                            "' is already registered with other ports or parameters; a Python "
                            "node type can be redefined only with the same ones");
  } else {
    if (Registry::global().find(name))
      throw py::value_error("node type '" + name + "' exists already (a built-in or plugin node)");
    Registry::global().add(std::move(spec), "python");
    signatures()[name] = signature;
  }
  factories()[py::str(name)] = std::move(factory);
}

}  // namespace

py::object python_error_of(Node* node) {
  if (auto* p = dynamic_cast<PyNode*>(node)) return p->error();
  return py::none();
}

void bind_python_nodes(py::module_& m) {
  m.attr("_node_factories") = py::dict();
  m.def("_register_node", &register_node, py::arg("name"), py::arg("inputs"), py::arg("outputs"),
        py::arg("params"), py::arg("summary"), py::arg("factory"));
}

}  // namespace hf::py_api
