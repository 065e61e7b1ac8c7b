#include "core/graph_config.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string_view>

#include "core/plugin.hpp"
#include "core/suggest.hpp"

namespace hf {
namespace {

// Non-empty, and only letters, digits and the characters of `also`.
bool made_of(const std::string& s, std::string_view also) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [&](unsigned char ch) {
    return std::isalnum(ch) || also.find(static_cast<char>(ch)) != std::string_view::npos;
  });
}

std::string loc(const std::string& file, const YAML::Mark& m) {
  if (m.line < 0) return file;
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

void check_keys(const YAML::Node& map, const std::vector<std::string>& known,
                const std::string& file, const std::string& what) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    if (std::find(known.begin(), known.end(), key) == known.end())
      throw ConfigError(loc(file, it->first.Mark()), "unknown key '" + key + "' in " + what +
                                                         "; expected one of: " + join(known));
  }
}

std::string scalar(const YAML::Node& n, const std::string& file, const std::string& what) {
  if (!n.IsScalar()) throw ConfigError(loc(file, n.Mark()), what + " must be a single value");
  return n.Scalar();
}

int integer(const YAML::Node& n, const std::string& file, const std::string& what, int lo, int hi) {
  const std::string s = scalar(n, file, what);
  try {
    size_t used = 0;
    const long v = std::stol(s, &used);
    if (used == s.size() && v >= lo && v <= hi) return static_cast<int>(v);
  } catch (const std::exception&) {
  }
  throw ConfigError(loc(file, n.Mark()), what + " must be an integer in [" + std::to_string(lo) +
                                             ", " + std::to_string(hi) + "], got '" + s + "'");
}

// yaml-cpp keeps both entries of a repeated key (a lookup finds the first, iteration sees both,
// so `frames: 5, frames: 7` in params ended as 7 and a second `nodes:` was ignored), and YAML says
// keys are unique: so every map in the document is checked. An alias shares its anchor's node
// (same Mark), so each collection is walked once however often it is referenced.
void check_duplicate_keys(const YAML::Node& root, const std::string& file) {
  std::set<std::pair<int, int>> seen;  // (position, type) of each collection walked
  std::vector<YAML::Node> todo{root};
  while (!todo.empty()) {
    const YAML::Node n = todo.back();
    todo.pop_back();
    if (!n.IsMap() && !n.IsSequence()) continue;
    if (!seen.insert({n.Mark().pos, static_cast<int>(n.Type())}).second) continue;
    if (n.IsSequence()) {
      for (const auto& e : n) todo.push_back(e);
      continue;
    }
    std::map<std::string, YAML::Mark> keys;
    for (auto it = n.begin(); it != n.end(); ++it) {
      // Every key of a graph file is a name: a list, a map or an empty key ("? - x", "? : y")
      // is refused here, once, so that the readers below may take each key as a string.
      if (!it->first.IsScalar())
        throw ConfigError(loc(file, it->first.Mark()),
                          "a key must be a plain name, not a list, a map or empty");
      const auto [first, fresh] = keys.emplace(it->first.Scalar(), it->first.Mark());
      if (!fresh)
        throw ConfigError(loc(file, it->first.Mark()),
                          "duplicate key '" + it->first.Scalar() + "' (first at line " +
                              std::to_string(first->second.line + 1) + ", column " +
                              std::to_string(first->second.column + 1) +
                              "); each key may appear once in a map");
      todo.push_back(it->first);
      todo.push_back(it->second);
    }
  }
}

// Text of a parameter value as YAML: scalars as written, sequences in flow style.
std::string value_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// "node.port" or "node.port@prev".
void parse_ref(const std::string& ref, InputConfig& in) {
  std::string r = ref;
  const std::string kPrev = "@prev";
  if (r.size() > kPrev.size() && r.compare(r.size() - kPrev.size(), kPrev.size(), kPrev) == 0) {
    in.prev = true;
    r.resize(r.size() - kPrev.size());
  }
  const auto dot = r.rfind('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == r.size())
    throw ConfigError(
        in.location,
        "input '" + in.port + "' must be 'node.port' or 'node.port@prev', got '" + ref + "'");
  in.from_node = r.substr(0, dot);
  in.from_port = r.substr(dot + 1);
}

Overflow parse_overflow(const std::string& s, const std::string& where) {
  if (s == "block") return Overflow::block;
  if (s == "drop_oldest") return Overflow::drop_oldest;
  throw ConfigError(where, "overflow must be 'block' or 'drop_oldest', got '" + s + "'");
}

NodeConfig parse_node(const YAML::Node& n, const std::string& file) {
  if (!n.IsMap())
    throw ConfigError(loc(file, n.Mark()),
                      "each entry of 'nodes' must be a map with 'id' and 'type'");
  check_keys(n, {"id", "type", "params", "inputs", "max_in_flight", "overflow", "queue_capacity"},
             file, "a node");
  NodeConfig c;
  c.location = loc(file, n.Mark());
  if (!n["id"]) throw ConfigError(c.location, "node has no 'id'");
  if (!n["type"]) throw ConfigError(c.location, "node has no 'type'");
  c.id = scalar(n["id"], file, "'id'");
  c.location = loc(file, n["id"].Mark());
  // Ids are read back in "id.port" and "--set id.param=v": letters, digits, '_' and '-'.
  if (!made_of(c.id, "_-") || std::isdigit(static_cast<unsigned char>(c.id[0])))
    throw ConfigError(c.location, "node id '" + c.id +
                                      "' must be letters, digits, '_' and '-', not starting "
                                      "with a digit (ids are read back in 'id.port')");
  c.type = scalar(n["type"], file, "'type'");
  c.type_location = loc(file, n["type"].Mark());
  if (const YAML::Node p = n["params"]) {
    if (!p.IsMap()) throw ConfigError(loc(file, p.Mark()), "'params' must be a map of name: value");
    for (auto it = p.begin(); it != p.end(); ++it) {
      const std::string name = it->first.as<std::string>();
      const std::string where = loc(file, it->second.Mark());
      if (it->second.IsMap())
        throw ConfigError(where, "parameter '" + name + "' must be a value or a list, not a map");
      c.params.push_back({name, {value_text(it->second), where}});
      c.param_locations[name] = loc(file, it->first.Mark());
    }
  }
  if (const YAML::Node ins = n["inputs"]) {
    if (!ins.IsMap())
      throw ConfigError(loc(file, ins.Mark()), "'inputs' must be a map of port: node.port");
    for (auto it = ins.begin(); it != ins.end(); ++it) {
      InputConfig in;
      in.port = it->first.as<std::string>();
      in.location = loc(file, it->second.Mark());
      const YAML::Node v = it->second;
      if (v.IsScalar()) {
        parse_ref(v.Scalar(), in);
      } else if (v.IsMap()) {
        check_keys(v, {"from", "overflow", "capacity"}, file, "an input");
        if (!v["from"]) throw ConfigError(in.location, "input '" + in.port + "' has no 'from'");
        parse_ref(scalar(v["from"], file, "'from'"), in);
        if (v["overflow"]) {
          in.overflow = scalar(v["overflow"], file, "'overflow'");
          parse_overflow(in.overflow, loc(file, v["overflow"].Mark()));
        }
        if (v["capacity"]) in.capacity = integer(v["capacity"], file, "'capacity'", 1, 1 << 20);
      } else {
        throw ConfigError(in.location,
                          "input '" + in.port + "' must be 'node.port' or a map with 'from'");
      }
      c.inputs.push_back(std::move(in));
    }
  }
  if (n["max_in_flight"])
    c.max_in_flight = integer(n["max_in_flight"], file, "'max_in_flight'", 1, 1 << 16);
  if (n["overflow"]) {
    c.overflow = scalar(n["overflow"], file, "'overflow'");
    parse_overflow(c.overflow, loc(file, n["overflow"].Mark()));
  }
  if (n["queue_capacity"])
    c.queue_capacity = integer(n["queue_capacity"], file, "'queue_capacity'", 1, 1 << 16);
  return c;
}

}  // namespace

const char* to_string(Overflow o) {
  return o == Overflow::block ? "block" : "drop_oldest";
}

GraphConfig parse_graph(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(loc(file, e.mark), "invalid YAML: " + e.msg);
  }
  check_duplicate_keys(root, file);
  if (!root.IsMap())
    throw ConfigError(file + ":1:1", "a graph file must be a map with 'graph' and 'nodes'");
  check_keys(root, {"graph", "description", "evaluation", "scheduler", "plugins", "nodes"}, file,
             "a graph file");
  GraphConfig g;
  g.file = file;
  if (!root["graph"]) throw ConfigError(file + ":1:1", "missing 'graph: <name>'");
  g.name = scalar(root["graph"], file, "'graph'");
  // The name is a folder name too (the default output folder out/<graph>/).
  const bool plain = made_of(g.name, "_-.") && std::isalnum(static_cast<unsigned char>(g.name[0]));
  if (!plain)
    throw ConfigError(loc(file, root["graph"].Mark()),
                      "graph name '" + g.name +
                          "' must be letters, digits, '_', '-' and '.', starting with a letter "
                          "or digit (it names the output folder out/<graph>/)");
  if (root["description"]) g.description = scalar(root["description"], file, "'description'");
  g.evaluation = root["evaluation"] ? scalar(root["evaluation"], file, "'evaluation'") : g.name;
  if (const YAML::Node s = root["scheduler"]) {
    if (!s.IsMap()) throw ConfigError(loc(file, s.Mark()), "'scheduler' must be a map");
    check_keys(s, {"threads", "max_in_flight"}, file, "'scheduler'");
    if (s["threads"]) g.threads = integer(s["threads"], file, "'threads'", 0, 1024);
    if (s["max_in_flight"])
      g.max_in_flight = integer(s["max_in_flight"], file, "'max_in_flight'", 1, 1 << 16);
  }
  if (const YAML::Node p = root["plugins"]) {
    if (!p.IsSequence())
      throw ConfigError(loc(file, p.Mark()), "'plugins' must be a list of paths");
    const auto dir = std::filesystem::path(file).parent_path();
    for (const auto& e : p) {
      std::filesystem::path path = expand_env(scalar(e, file, "a plugin path"));
      if (path.is_relative() && path.has_parent_path()) path = dir / path;
      g.plugins.push_back(path.string());
    }
  }
  const YAML::Node nodes = root["nodes"];
  if (!nodes || !nodes.IsSequence() || nodes.size() == 0)
    throw ConfigError(loc(file, nodes ? nodes.Mark() : root.Mark()),
                      "'nodes' must be a non-empty list");
  for (const auto& n : nodes) g.nodes.push_back(parse_node(n, file));
  return g;
}

namespace {
const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

void check_graph_file_stat(const struct stat& st, const std::string& file) {
  if (!S_ISREG(st.st_mode))
    throw ConfigError(file, std::string("cannot read graph file: it is ") + file_kind(st.st_mode) +
                                "; a graph file must be a regular file");
  if (st.st_size > kMaxGraphFileBytes)
    throw ConfigError(file, "cannot read graph file: it is " + std::to_string(st.st_size) +
                                " bytes, more than the limit of " +
                                std::to_string(kMaxGraphFileBytes) + " bytes");
}
}  // namespace

GraphConfig load_graph_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  // Stat first, so a device or FIFO is never opened (opening some devices does something); then
  // check the opened file again (O_NONBLOCK: a FIFO swapped in meanwhile cannot block the open)
  // and read no more than the limit, in case it was replaced or grew in between.
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0)
    throw ConfigError(file, std::string("cannot read graph file: ") + std::strerror(errno));
  check_graph_file_stat(st, file);
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
    throw ConfigError(file, std::string("cannot read graph file: ") + std::strerror(errno));
  std::string text;
  try {
    if (::fstat(fd, &st) != 0)
      throw ConfigError(file, std::string("cannot read graph file: ") + std::strerror(errno));
    check_graph_file_stat(st, file);
    char buf[65536];
    for (;;) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0)
        throw ConfigError(file, std::string("cannot read graph file: ") + std::strerror(errno));
      if (n == 0) break;
      text.append(buf, static_cast<size_t>(n));
      if (text.size() > static_cast<size_t>(kMaxGraphFileBytes))
        throw ConfigError(file, "cannot read graph file: it grew past the limit of " +
                                    std::to_string(kMaxGraphFileBytes) + " bytes while read");
    }
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  return parse_graph(text, file);
}

namespace {
NodeConfig& node_by_id(GraphConfig& g, const std::string& id, const std::string& where) {
  for (auto& n : g.nodes)
    if (n.id == id) return n;
  std::vector<std::string> ids;
  for (auto& n : g.nodes) ids.push_back(n.id);
  throw ConfigError(where, "no node '" + id + "' in graph '" + g.name + "'" +
                               did_you_mean(id, ids) + " (its nodes: " + join(ids) + ")");
}
}  // namespace

void apply_set(GraphConfig& g, const std::string& a) {
  const std::string where = "--set " + a;
  const auto eq = a.find('=');
  const auto dot = a.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq)
    throw ConfigError(where, "expected --set node_id.param=value");
  NodeConfig& n = node_by_id(g, a.substr(0, dot), where);
  const std::string name = a.substr(dot + 1, eq - dot - 1);
  const std::string text = a.substr(eq + 1);
  auto it =
      std::find_if(n.params.begin(), n.params.end(), [&](auto& p) { return p.first == name; });
  if (it != n.params.end())
    it->second = {text, where};
  else
    n.params.push_back({name, {text, where}});
  n.param_locations[name] = where;
}

void apply_swap(GraphConfig& g, const std::string& a, std::vector<std::string>* notes) {
  const std::string where = "--swap " + a;
  const auto eq = a.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == a.size())
    throw ConfigError(where, "expected --swap node_id=type");
  NodeConfig& n = node_by_id(g, a.substr(0, eq), where);
  const std::string type = a.substr(eq + 1);
  const NodeSpec* spec = Registry::global().find(type);
  if (!spec) {
    std::string msg = "unknown node type '" + type + "'";
    throw ConfigError(where, msg + unknown_type_hint(type));
  }
  n.type = type;
  n.type_location = where;
  std::vector<std::string> dropped;
  std::erase_if(n.params, [&](const auto& p) {
    if (spec->find_param(p.first)) return false;
    dropped.push_back(p.first);
    return true;
  });
  if (!dropped.empty() && notes)
    notes->push_back(where + ": parameters not known to '" + type + "' dropped: " + join(dropped));
}

int ValidGraph::find(const std::string& id) const {
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].id == id) return static_cast<int>(i);
  return -1;
}

namespace {

std::vector<std::string> port_names(const std::vector<PortSpec>& ports) {
  std::vector<std::string> v;
  for (auto& p : ports) v.push_back(p.name);
  return v;
}

bool types_compatible(const std::string& given, const std::string& wanted) {
  return given == wanted || given == "any" || wanted == "any";
}

// Where parameter `name` of node `c` was written (its last value: --set appends), else the node.
std::string param_location(const NodeConfig& c, const std::string& name) {
  std::string where = c.location;
  for (const auto& [n, src] : c.params)
    if (n == name) where = src.location;
  return where;
}

}  // namespace

std::vector<ParamValue> check_params(const NodeSpec& s, const NodeConfig& c) {
  std::vector<ParamValue> values;
  for (const auto& p : s.params) values.push_back(p.default_value);
  for (const auto& [name, src] : c.params) {
    const ParamSpec* p = s.find_param(name);
    if (!p) {
      std::vector<std::string> known;
      for (auto& q : s.params) known.push_back(q.name);
      throw ConfigError(src.location,
                        "unknown parameter '" + name + "' for node '" + c.id + "' (" + c.type +
                            ")" + did_you_mean(name, known) +
                            " (its parameters: " + (known.empty() ? "none" : join(known)) + ")");
    }
    ParamValue val;
    try {
      val = parse_param(*p, src.text, src.location);
    } catch (const ConfigError& e) {
      // "<where>: parameter 'x' expects ..." -> "<where>: parameter 'x' of node 'id' (type) ..."
      std::string msg = e.what();
      const std::string key = "parameter '" + name + "'";
      if (const auto at = msg.find(key); at != std::string::npos)
        msg.insert(at + key.size(), " of node '" + c.id + "' (" + c.type + ")");
      throw ConfigError(msg);
    }
    if (std::string why = p->check(val); !why.empty())
      throw ConfigError(src.location, "parameter '" + name + "' of node '" + c.id + "' " + why +
                                          ", got " + to_string(val));
    values[p - s.params.data()] = std::move(val);
  }
  if (s.check) {
    if (const auto issue = s.check(ParamSet(&s, values))) {
      const std::string where = param_location(c, issue->param);
      const ParamSpec* p = s.find_param(issue->param);
      throw ConfigError(where, "parameter '" + issue->param + "' of node '" + c.id + "' (" +
                                   c.type + ") " + issue->why +
                                   (p ? ", got " + to_string(values[p - s.params.data()]) : ""));
    }
  }
  return values;
}

NodeConfig added_node(const std::string& id, const std::string& type, const std::string& port,
                      const std::string& from, const std::string& tool) {
  const auto dot = from.rfind('.');
  if (dot == std::string::npos) throw ConfigError(tool + ": port '" + from + "' must be node.port");
  NodeConfig c;
  c.id = id;
  c.type = type;
  c.location = c.type_location = tool;
  InputConfig in;
  in.port = port;
  in.location = tool + ": " + from;
  in.from_node = from.substr(0, dot);
  in.from_port = from.substr(dot + 1);
  c.inputs.push_back(in);
  return c;
}

NodeConfig parse_node_snippet(const std::string& text, const std::string& file) {
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(loc(file, e.mark), "invalid YAML: " + e.msg);
  }
  check_duplicate_keys(n, file);
  if (n.IsMap() && !n["id"]) n["id"] = "node";
  return parse_node(n, file);
}

namespace {

// Every output path stays inside the output folder (unless allowed), and no two writers share
// one: `outputs` maps each normalised path to where it was given.
void check_output_paths(const GraphConfig& g, const NodeConfig& c, const NodeSpec& s,
                        const std::vector<ParamValue>& values,
                        std::map<std::string, std::string>& outputs) {
  for (size_t i = 0; i < s.params.size(); ++i) {
    if (s.params[i].path != PathRole::output) continue;
    const auto* text = std::get_if<std::string>(&values[i]);
    if (!text || text->empty()) continue;
    const std::string where = param_location(c, s.params[i].name);
    const std::filesystem::path p = std::filesystem::path(*text).lexically_normal();
    const bool leaves = p.is_absolute() || (!p.empty() && *p.begin() == "..");
    if (leaves && !g.allow_outside_out)
      throw ConfigError(where, "output '" + s.params[i].name + "' of node '" + c.id + "' is '" +
                                   *text +
                                   "', outside the output folder (--out): give a path inside "
                                   "it, or run with --allow-outside-out");
    const auto [it, fresh] = outputs.emplace(p.string(), where);
    if (!fresh)
      throw ConfigError(where, "output '" + s.params[i].name + "' of node '" + c.id + "' is '" +
                                   *text + "', which another writer already writes (" + it->second +
                                   "): each output needs its own path");
  }
}

}  // namespace

ValidGraph validate(const GraphConfig& g, const Registry& reg) {
  const size_t n = g.nodes.size();
  std::map<std::string, std::string> outputs;  // output path -> where it was given
  std::map<std::string, size_t> index;
  std::vector<const NodeSpec*> specs(n);
  for (size_t i = 0; i < n; ++i) {
    const NodeConfig& c = g.nodes[i];
    if (auto [it, fresh] = index.emplace(c.id, i); !fresh)
      throw ConfigError(c.location, "duplicate node id '" + c.id + "' (first defined at " +
                                        g.nodes[it->second].location + ")");
    specs[i] = reg.find(c.type);
    if (!specs[i]) {
      std::string msg = "unknown node type '" + c.type + "'";
      msg += unknown_type_hint(c.type, reg) + " ('handflow nodes' lists all)";
      throw ConfigError(c.type_location, msg);
    }
  }

  std::vector<ValidNode> out(n);
  std::vector<std::vector<size_t>> deps(n);  // same-frame predecessors
  for (size_t i = 0; i < n; ++i) {
    const NodeConfig& c = g.nodes[i];
    const NodeSpec& s = *specs[i];
    ValidNode& v = out[i];
    v.id = c.id;
    v.spec = &s;
    v.params = check_params(s, c);
    check_output_paths(g, c, s, v.params, outputs);
    v.inputs.resize(s.inputs.size());
    std::vector<bool> bound(s.inputs.size(), false);
    bool has_same_frame_input = false;
    for (const InputConfig& in : c.inputs) {
      const int port = s.input_index(in.port);
      if (port < 0)
        throw ConfigError(in.location, "node '" + c.id + "' (" + c.type + ") has no input '" +
                                           in.port + "'; its inputs are: " +
                                           (s.inputs.empty() ? "none (it is a source)"
                                                             : join(port_names(s.inputs))));
      auto from = index.find(in.from_node);
      if (from == index.end()) {
        std::vector<std::string> ids;
        for (auto& [id, _] : index) ids.push_back(id);
        std::sort(ids.begin(), ids.end(), [&](auto& a, auto& b) {
          return edit_distance(a, in.from_node) < edit_distance(b, in.from_node);
        });
        ids.resize(std::min<size_t>(ids.size(), 3));
        throw ConfigError(in.location, "input '" + in.port + "' of node '" + c.id +
                                           "' reads unknown node '" + in.from_node +
                                           "'; did you mean: " + join(ids) + "?");
      }
      const NodeSpec& fs = *specs[from->second];
      const int fport = fs.output_index(in.from_port);
      if (fport < 0)
        throw ConfigError(
            in.location,
            "node '" + in.from_node + "' (" + fs.name + ") has no output '" + in.from_port +
                "'; its outputs are: " +
                (fs.outputs.empty() ? "none (it is a sink)" : join(port_names(fs.outputs))));
      ValidInput& vi = v.inputs[port];
      vi.from_node = static_cast<int>(from->second);
      vi.from_output = fport;
      vi.prev = in.prev;
      if (!in.overflow.empty()) vi.overflow = parse_overflow(in.overflow, in.location);
      vi.capacity = in.capacity ? in.capacity : (vi.overflow == Overflow::drop_oldest ? 1 : 0);
      bound[port] = true;
      if (!in.prev) {
        has_same_frame_input = true;
        deps[i].push_back(from->second);
      }
    }
    for (size_t p = 0; p < s.inputs.size(); ++p)
      if (!bound[p] && !s.inputs[p].optional)
        throw ConfigError(c.location, "missing input '" + s.inputs[p].name + "' of node '" + c.id +
                                          "' (" + c.type + ", expects " + s.inputs[p].type + ": " +
                                          s.inputs[p].doc + ")");
    if (!s.inputs.empty() && !has_same_frame_input && !c.inputs.empty())
      throw ConfigError(
          c.location,
          "node '" + c.id +
              "' reads only @prev inputs; it needs at least one input of the current frame");
    if (s.is_source()) {
      v.max_in_flight = c.max_in_flight ? c.max_in_flight : g.max_in_flight;
      if (!c.overflow.empty()) {
        v.overflow = parse_overflow(c.overflow, c.location);
        v.overflow_set = true;
      }
      if (c.queue_capacity) v.queue_capacity = c.queue_capacity;
    } else if (c.max_in_flight || !c.overflow.empty() || c.queue_capacity) {
      throw ConfigError(c.location,
                        "max_in_flight, overflow and queue_capacity apply to sources only; "
                        "set 'overflow' on an input edge instead");
    }
  }

  // Topological order over same-frame edges (Kahn); what remains is a cycle.
  std::vector<int> indegree(n, 0);
  std::vector<std::vector<size_t>> succ(n);
  for (size_t i = 0; i < n; ++i)
    for (size_t d : deps[i]) {
      succ[d].push_back(i);
      ++indegree[i];
    }
  std::vector<size_t> order;
  for (size_t i = 0; i < n; ++i)
    if (indegree[i] == 0) order.push_back(i);
  for (size_t k = 0; k < order.size(); ++k)
    for (size_t s : succ[order[k]])
      if (--indegree[s] == 0) order.push_back(s);
  if (order.size() != n) {
    // Walk the remaining nodes to name one cycle.
    size_t start = 0;
    while (indegree[start] == 0) ++start;
    std::vector<size_t> path{start};
    std::set<size_t> seen{start};
    size_t cur = start;
    for (;;) {
      size_t next = n;
      for (size_t d : deps[cur])
        if (indegree[d] != 0) next = d;
      if (seen.count(next)) {
        path.erase(path.begin(), std::find(path.begin(), path.end(), next));
        path.push_back(next);
        break;
      }
      seen.insert(next);
      path.push_back(next);
      cur = next;
    }
    std::reverse(path.begin(), path.end());
    std::vector<std::string> ids;
    for (size_t p : path) ids.push_back(g.nodes[p].id);
    std::string where = g.nodes[path[1]].location;
    for (const auto& in : g.nodes[path[1]].inputs)
      if (in.from_node == g.nodes[path[0]].id) where = in.location;
    throw ConfigError(where, "cycle without @prev: " + join(ids, " -> ") +
                                 "; mark the feedback input as 'node.port@prev'");
  }

  // Output types and image formats, resolving `output_like` in topological order.
  std::vector<std::vector<std::vector<std::string>>> formats(n);  // [node][output]
  for (size_t i = 0; i < n; ++i)
    for (const auto& o : specs[i]->outputs) {
      out[i].output_types.push_back(o.type);
      formats[i].push_back(o.formats);
    }
  for (size_t i : order) {
    const NodeSpec& s = *specs[i];
    for (size_t o = 0; o < s.outputs.size(); ++o)
      if (!s.outputs[o].like.empty()) {
        const ValidInput& vi = out[i].inputs[s.input_index(s.outputs[o].like)];
        if (vi.from_node >= 0 && !vi.prev) {
          out[i].output_types[o] = out[vi.from_node].output_types[vi.from_output];
          formats[i][o] = formats[vi.from_node][vi.from_output];
        }
      }
  }
  for (size_t i = 0; i < n; ++i) {
    const NodeSpec& s = *specs[i];
    for (size_t p = 0; p < s.inputs.size(); ++p) {
      const ValidInput& vi = out[i].inputs[p];
      if (vi.from_node < 0) continue;
      const std::string& given = out[vi.from_node].output_types[vi.from_output];
      if (!types_compatible(given, s.inputs[p].type)) {
        std::string where = g.nodes[i].location;
        for (const auto& in : g.nodes[i].inputs)
          if (in.port == s.inputs[p].name) where = in.location;
        throw ConfigError(where, "type mismatch: input '" + s.inputs[p].name + "' of node '" +
                                     g.nodes[i].id + "' expects " + s.inputs[p].type + ", but '" +
                                     g.nodes[vi.from_node].id + "." +
                                     specs[vi.from_node]->outputs[vi.from_output].name +
                                     "' gives " + given);
      }
      const auto& gives = formats[vi.from_node][vi.from_output];
      const auto& takes = s.inputs[p].formats;
      if (!gives.empty() && !takes.empty() &&
          std::none_of(gives.begin(), gives.end(), [&](const std::string& f) {
            return std::find(takes.begin(), takes.end(), f) != takes.end();
          })) {
        std::string where = g.nodes[i].location;
        for (const auto& in : g.nodes[i].inputs)
          if (in.port == s.inputs[p].name) where = in.location;
        throw ConfigError(where, "image format mismatch: input '" + s.inputs[p].name +
                                     "' of node '" + g.nodes[i].id + "' (" + s.name + ") accepts " +
                                     join(takes) + ", but '" + g.nodes[vi.from_node].id + "." +
                                     specs[vi.from_node]->outputs[vi.from_output].name +
                                     "' gives " + join(gives));
      }
    }
  }

  // What the scheduler would refuse, refused here too (validate and run agree).
  size_t n_sources = 0;
  for (const NodeSpec* sp : specs) n_sources += sp->is_source();
  if (n > 0 && n_sources == 0)
    throw ConfigError(g.file, "graph '" + g.name + "' has no source node");
  if (n > 0 && n_sources == n)
    throw ConfigError(g.file, "graph '" + g.name + "' has only sources; add a sink");

  ValidGraph vg;
  vg.name = g.name;
  vg.description = g.description;
  vg.file = g.file;
  vg.threads = g.threads;
  std::vector<int> new_index(n);
  for (size_t k = 0; k < n; ++k) new_index[order[k]] = static_cast<int>(k);
  for (size_t k = 0; k < n; ++k) {
    ValidNode v = std::move(out[order[k]]);
    for (auto& in : v.inputs)
      if (in.from_node >= 0) in.from_node = new_index[in.from_node];
    vg.nodes.push_back(std::move(v));
  }
  return vg;
}

namespace {
// A DOT double-quoted string's content.
std::string dot_escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out;
}
}  // namespace

std::string to_dot(const ValidGraph& g) {
  // Ids and graph names are plain (parse checks), plugin type and port names need not be.
  auto q = [](const std::string& s) { return "\"" + dot_escape(s) + "\""; };
  std::ostringstream o;
  o << "digraph " << q(g.name)
    << " {\n  rankdir=LR;\n  node [shape=box, fontname=\"Helvetica\"];\n";
  for (const auto& n : g.nodes)
    o << "  " << q(n.id) << " [label=\"" << dot_escape(n.id) << "\\n(" << dot_escape(n.spec->name)
      << ")\"" << (n.spec->is_source() ? ", style=filled, fillcolor=\"#e0f0ff\"" : "") << "];\n";
  for (const auto& n : g.nodes)
    for (size_t p = 0; p < n.inputs.size(); ++p) {
      const ValidInput& in = n.inputs[p];
      if (in.from_node < 0) continue;
      const ValidNode& f = g.nodes[in.from_node];
      o << "  " << q(f.id) << " -> " << q(n.id)
        << " [label=" << q(f.spec->outputs[in.from_output].name + " -> " + n.spec->inputs[p].name)
        << (in.prev ? ", style=dashed, constraint=false" : "") << "];\n";
    }
  o << "}\n";
  return o.str();
}

}  // namespace hf
