// Graph files: YAML -> GraphConfig (syntax, with a location for every item) -> ValidGraph
// (types, ports, parameters, ranges and cycles checked against the registry). Everything that
// can be wrong with a graph is found here, before the first frame, and reported as
// "file:line:col: what was expected".
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/node.hpp"
#include "core/registry.hpp"

namespace hf {

enum class Overflow { block, drop_oldest };
const char* to_string(Overflow o);

// `from: camera.depth` or `palm.center@prev` (the previous frame's value; empty on frame 0).
struct InputConfig {
  std::string port;  // this node's input port
  std::string from_node, from_port;
  bool prev = false;
  std::string overflow;  // "", "block" or "drop_oldest"
  int capacity = 0;      // with drop_oldest: frames that may wait before the oldest is dropped
  std::string location;
};

struct NodeConfig {
  std::string id, type;
  std::string location, type_location;
  std::vector<std::pair<std::string, ParamSource>> params;  // in file order; --set appends
  std::map<std::string, std::string> param_locations;
  std::vector<InputConfig> inputs;
  // Sources only (0 / "" = the graph's or the node's default).
  int max_in_flight = 0;
  std::string overflow;
  int queue_capacity = 0;
};

struct GraphConfig {
  std::string file;  // for messages
  std::string name, description;
  // Which `handflow eval` evaluation scores this graph (`evaluation:`; default: its name). A
  // variant of a documented graph (its own name, so its own out/<graph>/) names its base's.
  std::string evaluation;
  int threads = 0;                   // 0 = all cores
  int max_in_flight = 0;             // 0: default_max_in_flight() (core/scheduler.hpp) at run time
  std::vector<std::string> plugins;  // resolved relative to the graph file
  std::vector<NodeConfig> nodes;
  // Output paths (PathRole::output parameters) must stay inside the output folder (--out):
  // relative, without ".." leaving it. --allow-outside-out sets this.
  bool allow_outside_out = false;
};

// The largest graph file read. The biggest graph in graphs/ is a few KiB; the limit only stops a
// wrong path (a log, a video, /dev/zero) from being read into memory and handed to the parser.
inline constexpr long kMaxGraphFileBytes = 4L << 20;

// Parses YAML text; throws ConfigError with file:line:col.
GraphConfig parse_graph(const std::string& text, const std::string& file);
// Reads and parses a graph file: a regular file (not a FIFO, device or directory) of at most
// kMaxGraphFileBytes, else ConfigError naming the file and why.
GraphConfig load_graph_file(const std::filesystem::path& path);

// `--set id.param=value` (value is YAML: 60, true, [1, 2], text).
void apply_set(GraphConfig& g, const std::string& assignment);
// `--swap id=type`. Parameters the new type does not have are dropped, with a warning in `notes`.
void apply_swap(GraphConfig& g, const std::string& assignment, std::vector<std::string>* notes);

struct ValidInput {
  int from_node = -1;    // index into ValidGraph::nodes
  int from_output = -1;  // output port index of that node
  bool prev = false;
  Overflow overflow = Overflow::block;
  int capacity = 0;
};

struct ValidNode {
  std::string id;
  const NodeSpec* spec = nullptr;
  std::vector<ParamValue> params;  // spec order, defaults filled in, paths resolved
  std::vector<ValidInput> inputs;  // spec input order
  std::vector<std::string> output_types;
  int max_in_flight = 0;
  Overflow overflow = Overflow::block;
  bool overflow_set = false;  // false: the source's own default (live -> drop_oldest)
  int queue_capacity = 2;
};

struct ValidGraph {
  std::string name, description, file;
  int threads = 0;
  std::vector<ValidNode> nodes;  // topological order (ignoring @prev edges)
  int find(const std::string& id) const;
};

// Checks one node's parameters against its spec: defaults filled in, spec order.
std::vector<ParamValue> check_params(const NodeSpec& spec, const NodeConfig& node);
// One node entry ("type: x\nparams: {...}"; id optional) as a NodeRunner reads it.
// A node a tool adds to a graph (an evaluation's collector, --show's windows): `type` with its
// input `port` reading `from` ("node.port"); `tool` stands where a file location would be.
NodeConfig added_node(const std::string& id, const std::string& type, const std::string& port,
                      const std::string& from, const std::string& tool);

NodeConfig parse_node_snippet(const std::string& yaml, const std::string& where);

// Checks `g` against `reg`; throws ConfigError naming the first problem and its location.
ValidGraph validate(const GraphConfig& g, const Registry& reg);

// Graphviz DOT of a validated graph (feedback edges dashed).
std::string to_dot(const ValidGraph& g);

}  // namespace hf
