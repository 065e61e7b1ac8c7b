// `handflow split GRAPH --at NODE_ID`: cuts a graph into two files that run as two processes
// joined by DDS topics (plugins/dds). The first holds NODE_ID and every node it depends on (its
// same-frame ancestors); the second everything else. Each output of the first part that the
// second reads becomes a topic: a dds_publish in the first file, a dds_subscribe in the second
// (id <node>_<port>) whose `out` replaces the output in its readers' inputs. The QoS follows the
// cut edges: reliable with depth 4 when every reader blocks (`overflow: block`, the default),
// best effort with the readers' largest `capacity` when they all drop (`drop_oldest`). The
// publisher waits for its subscriber before the first frame, so a reliable cut loses nothing.
#include <yaml-cpp/yaml.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "core/command.hpp"
#include "core/error.hpp"

namespace hf {

namespace {

namespace fs = std::filesystem;

struct Cut {
  int node = -1, port = -1;  // the output in part A
  std::string topic, message, sub_id;
  bool best_effort = true;
  int depth = 0;
};

// The DDS message of an output type (plugins/dds/README.md), or "" when it has no wire form
// that the reader can use: a Mat crosses as an image, anything else with a JSON form as its JSON
// (which only readers taking any type, such as jsonl_writer, can use).
// (dds_publish checks at run time that the type has a JSON form).
std::string message_for(const std::string& type, const std::string& reader_type) {
  if (type == "Mat") return "image";
  if (reader_type != "any" || type == "any") return "";
  return "json";
}

// A value on one line: maps and lists in flow style ({a: 1}, [1, 2]), as graph files write them.
std::string flow(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

YAML::Node dds_node(const std::string& id, const std::string& type, const YAML::Node& inputs,
                    const Cut& c, const std::string& domain, bool publisher) {
  YAML::Node n;
  n["id"] = id;
  n["type"] = type;
  if (inputs.IsMap()) n["inputs"] = inputs;
  YAML::Node p;
  p["topic"] = c.topic;
  if (!domain.empty()) p["domain"] = std::stoi(domain);
  p["message"] = c.message;
  p["reliability"] = c.best_effort ? "best_effort" : "reliable";
  p["depth"] = c.depth;
  if (publisher && !c.best_effort) p["wait_for_subscribers"] = 1;
  n["params"] = p;
  return n;
}

// The plugins: entry for dds.so, as a graph file beside `dir` reads it: the graphs/ form
// (${HANDFLOW_BUILD_DIR:-../build}/...) where that finds this binary's build, else this binary's
// build folder as the default.
std::string dds_plugin_entry(const fs::path& dir) {
  std::error_code ec;
  const fs::path build = fs::canonical("/proc/self/exe", ec).parent_path();
  const fs::path mine = build / "plugins" / "dds.so";
  if (fs::exists(dir / "../build/plugins/dds.so", ec) &&
      fs::equivalent(dir / "../build/plugins/dds.so", mine, ec))
    return "${HANDFLOW_BUILD_DIR:-../build}/plugins/dds.so";
  return "${HANDFLOW_BUILD_DIR:-" + build.string() + "}/plugins/dds.so";
}

void write_file(const fs::path& path, const std::string& header, const YAML::Node& root) {
  std::string text = header;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key == "nodes") continue;
    text += key + ": " + flow(kv.second) + "\n";
  }
  text += "nodes:\n";
  for (const auto& n : root["nodes"]) {
    bool first = true;
    for (const auto& kv : n) {
      text +=
          (first ? "  - " : "    ") + kv.first.as<std::string>() + ": " + flow(kv.second) + "\n";
      first = false;
    }
  }
  write_file_atomic(path.string(), text);
}

struct SplitArgs {
  GraphArgs graph;
  std::string at, out_a, out_b, domain;
  bool force = false;
};

int split_command(const SplitArgs& args) {
  std::string at = args.at, out_a = args.out_a, out_b = args.out_b, domain = args.domain;
  const bool force = args.force;
  if (!domain.empty()) {
    char* end = nullptr;
    const long d = std::strtol(domain.c_str(), &end, 10);
    if (*end != '\0' || d < 0 || d > 232)
      throw ConfigError("--domain " + domain + ": a DDS domain id in [0, 232] is needed");
  }
  const GraphArgs& ga = args.graph;
  const ValidGraph g = load_graph(ga);
  const int cut_node = g.find(at);
  if (cut_node < 0)
    throw ConfigError("split: --at " + at + ": graph '" + g.name + "' has no node '" + at + "'");

  // Part A: the cut node and its same-frame ancestors.
  std::vector<bool> in_a(g.nodes.size(), false);
  std::vector<int> stack{cut_node};
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    if (in_a[i]) continue;
    in_a[i] = true;
    for (const auto& in : g.nodes[i].inputs)
      if (in.from_node >= 0 && !in.prev) stack.push_back(in.from_node);
  }
  bool b_empty = true;
  for (size_t i = 0; i < g.nodes.size(); ++i) b_empty = b_empty && in_a[i];
  if (b_empty)
    throw ConfigError("split: --at " + at + ": every node of '" + g.name +
                      "' is upstream of it, so the second part would be empty");

  std::map<std::pair<int, int>, Cut> cuts;
  std::set<std::string> ids;
  for (const auto& n : g.nodes) ids.insert(n.id);
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    const ValidNode& n = g.nodes[i];
    for (size_t k = 0; k < n.inputs.size(); ++k) {
      const ValidInput& in = n.inputs[k];
      if (in.from_node < 0 || in_a[i] == in_a[in.from_node]) continue;
      const ValidNode& from = g.nodes[in.from_node];
      const std::string edge = from.id + "." + from.spec->outputs[in.from_output].name +
                               (in.prev ? "@prev" : "") + " -> " + n.id + "." +
                               n.spec->inputs[k].name;
      if (in_a[i])
        throw ConfigError("split: --at " + at + ": the feedback edge " + edge +
                          " would run from the second part back into the first; cut after " +
                          "a node that no feedback edge reaches");
      Cut& c = cuts[{in.from_node, in.from_output}];
      const PortSpec& out = from.spec->outputs[in.from_output];
      const std::string type = from.output_types[in.from_output];
      const std::string msg = message_for(type, n.spec->inputs[k].type);
      if (msg.empty())
        throw ConfigError("split: --at " + at + ": the edge " + edge + " carries a " + type +
                          ", which crosses DDS only as an image (Mat) or as its JSON form " +
                          "(for readers of any type, e.g. jsonl_writer), and " + n.id +
                          " needs a " + n.spec->inputs[k].type);
      if (c.node < 0) {
        c.node = in.from_node;
        c.port = in.from_output;
        c.topic = g.name + "/" + from.id + "/" + out.name;
        c.message = msg;
        c.sub_id = from.id + "_" + out.name;
        while (ids.count(c.sub_id)) c.sub_id += "_dds";
        ids.insert(c.sub_id);
      }
      // Best effort only when every reader drops; the depth is the largest capacity.
      const bool drops = in.overflow == Overflow::drop_oldest;
      c.best_effort = c.best_effort && drops;
      c.depth = std::max(c.depth, drops ? std::max(1, in.capacity) : 4);
    }
  }

  const fs::path src(ga.graph);
  const YAML::Node root = YAML::LoadFile(src.string());
  const fs::path dir = src.parent_path();
  const std::string stem =
      src.filename().string().substr(0, src.filename().string().rfind(".yaml"));
  if (out_a.empty()) out_a = (dir / (stem + ".dds_" + at + ".yaml")).string();
  if (out_b.empty()) out_b = (dir / (stem + ".dds_rest.yaml")).string();

  for (const std::string& f : {out_a, out_b})
    if (!force && fs::exists(f))
      throw ConfigError("split: " + f + " exists (--force replaces it, or --out-first / " +
                        "--out-second name other files)");
  YAML::Node a, b;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key == "nodes") continue;
    a[key] = YAML::Clone(kv.second);
    b[key] = YAML::Clone(kv.second);
  }
  a["graph"] = g.name + "_dds_" + at;
  b["graph"] = g.name + "_dds_rest";
  for (auto [part, file] : {std::pair{&a, out_a}, std::pair{&b, out_b}}) {
    (*part).remove("evaluation");
    YAML::Node plugins =
        (*part)["plugins"] ? (*part)["plugins"] : YAML::Node(YAML::NodeType::Sequence);
    plugins.push_back(dds_plugin_entry(fs::absolute(file).parent_path()));
    (*part)["plugins"] = plugins;
  }
  YAML::Node nodes_a(YAML::NodeType::Sequence), nodes_b(YAML::NodeType::Sequence);
  std::map<std::string, const Cut*> by_output;  // "node.port" -> cut
  for (const auto& [key, c] : cuts)
    by_output[g.nodes[c.node].id + "." + g.nodes[c.node].spec->outputs[c.port].name] = &c;
  for (const auto& [key, c] : cuts) {
    YAML::Node sub = dds_node(c.sub_id, "dds_subscribe", YAML::Node(), c, domain, false);
    nodes_b.push_back(sub);
  }
  for (const auto& n : root["nodes"]) {
    const std::string id = n["id"].as<std::string>();
    const int i = g.find(id);
    YAML::Node copy = YAML::Clone(n);
    if (i >= 0 && in_a[i]) {
      nodes_a.push_back(copy);
      continue;
    }
    if (YAML::Node inputs = copy["inputs"]) {
      for (auto kv : inputs) {
        YAML::Node v = kv.second;
        const bool map = v.IsMap();
        std::string from = map ? v["from"].as<std::string>() : v.as<std::string>();
        const std::string plain = from.substr(0, from.find('@'));
        const std::string suffix = from.substr(plain.size());
        auto it = by_output.find(plain);
        if (it == by_output.end()) continue;
        const std::string repl = it->second->sub_id + ".out" + suffix;
        if (map)
          v["from"] = repl;
        else
          inputs[kv.first] = repl;
      }
    }
    nodes_b.push_back(copy);
  }
  for (const auto& [key, c] : cuts) {
    const std::string out = g.nodes[c.node].id + "." + g.nodes[c.node].spec->outputs[c.port].name;
    YAML::Node inputs;
    inputs["in"] = out;
    nodes_a.push_back(dds_node("pub_" + c.sub_id, "dds_publish", inputs, c, domain, true));
  }
  a["nodes"] = nodes_a;
  b["nodes"] = nodes_b;
  const std::string header = "# Split from " + src.string() + " by `handflow split --at " + at +
                             "` (plugins/dds).\n# Run both, with the same CYCLONEDDS_URI and " +
                             "domain (ROS_DOMAIN_ID or --domain).\n";
  write_file(out_a, header + "# First part: " + at + " and what it needs, publishing.\n", a);
  write_file(out_b, header + "# Second part: subscribing, the rest of the graph.\n", b);
  std::printf("split '%s' at '%s': %s (%zu nodes), %s (%zu nodes), %zu topics\n", g.name.c_str(),
              at.c_str(), out_a.c_str(), nodes_a.size(), out_b.c_str(), nodes_b.size(),
              cuts.size());
  for (const auto& [key, c] : cuts)
    std::printf("  rt/%s: %s, %s, depth %d\n", c.topic.c_str(), c.message.c_str(),
                c.best_effort ? "best effort" : "reliable", c.depth);
  return kExitOk;
}

}  // namespace

HF_REGISTER_COMMAND(
    "split", "cut a graph after NODE_ID into two graph files joined by DDS topics (plugins/dds)",
    [](CLI::App& app) {
      auto a = std::make_shared<SplitArgs>();
      add_graph_options(app, a->graph, {"--plugin"});
      app.add_option("--at", a->at, "the last node of the first part")
          ->type_name("NODE_ID")
          ->required();
      app.add_option("--out-first", a->out_a,
                     "the first part's file (default GRAPH's folder, <stem>.dds_<NODE_ID>.yaml)")
          ->type_name("FILE");
      app.add_option("--out-second", a->out_b,
                     "the second part's file (default <stem>.dds_rest.yaml)")
          ->type_name("FILE");
      app.add_option("--domain", a->domain, "DDS domain id, 0..232 (default ROS_DOMAIN_ID)")
          ->type_name("D");
      app.add_flag("--force", a->force, "replace the output files when they exist");
      return [a] { return split_command(*a); };
    })

}  // namespace hf
