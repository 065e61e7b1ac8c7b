// The node contract: what a node declares (ports, parameters, concurrency) and the lifecycle the
// scheduler and the NodeRunner drive (construct with Params -> open -> process per frame -> close;
// reset between streams).
//
// A node is written like this (see nodes/generic/identity.cpp):
//
//   struct IdentityParams { int64_t work_us = 0; };
//   class Identity final : public hf::Node {
//    public:
//     using Params = IdentityParams;
//     static hf::NodeSpec spec() {
//       return hf::SpecBuilder<Identity>("identity", "generic")
//           .summary("Passes its input through, optionally after busy work.")
//           .input<hf::AnyType>("in", "any packet")
//           .output_like("out", "in", "the same packet")
//           .param(&Params::work_us, "work_us", "busy-spin this long per frame", 0, 10'000'000)
//           .parallel()
//           .example("- id: work\n  type: identity\n  inputs: { in: src.image }")
//           .build();
//     }
//     explicit Identity(const Params& p) : p_(p) {}
//     void process(hf::ProcessContext& ctx) override;
//    private:
//     Params p_;
//   };
//   HF_REGISTER_NODE(Identity)   // in the .cpp
#pragma once

#include <atomic>
#include <chrono>

#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "core/packet.hpp"
#include "core/params.hpp"

namespace hf {

enum class Concurrency { serial, parallel };

struct PortSpec {
  std::string name;
  std::string type;  // a TypeName, or "any"
  std::string doc;
  std::string like;  // outputs only: the output's type is that of this input port ("" = `type`)
  bool optional = false;  // inputs only: may be left unconnected (then always empty)
  // Inputs only: the node may take the value instead of copying it (ProcessContext::take).
  bool takes = false;
  // The type has a JSON form (TypeOps::to_json), i.e. jsonl_writer writes its value; each such
  // type has a section in docs/outputs.md (tests/e2e/outputs_doc_test.cpp checks). False for "any".
  bool json = false;
  // Mat ports only: the image formats (cv::Mat types as "8UC3", "16UC1") an input accepts or an
  // output emits; empty = any, or not declared. `validate` refuses an edge whose two ends both
  // declare formats and share none (an output_like output emits what its input is given).
  std::vector<std::string> formats;
};

class Node;
class ParamSet;

// What a spec's own check found wrong with a parameter value: which parameter, and why ("must
// contain exactly one %d"). Reported like a range error, at the value's file:line:col.
struct ParamIssue {
  std::string param;
  std::string why;
};

struct NodeSpec {
  std::string name;
  std::string stage;  // nodes/<stage>/ folder: capture, segment, hand, ...
  std::string summary;
  std::string reference;  // the document and section it implements, if any
  std::string example;    // a YAML snippet
  std::vector<PortSpec> inputs, outputs;
  std::vector<ParamSpec> params;
  Concurrency concurrency = Concurrency::serial;
  // After the last frame the graph runs one flush frame (Timestamp::end_of_stream, every source
  // output empty) for this node to emit what it still holds, e.g. a gesture still in progress.
  bool flush = false;
  // Builds the node from checked parameter values (every param present).
  std::function<std::unique_ptr<Node>(const ParamSet&)> factory;
  // Checks the values beyond each one's type and range (a pattern's syntax, values that
  // contradict each other) when the graph is validated; null = nothing more to check.
  // SpecBuilder::check adds one rule at a time; the first rule that finds an issue reports it.
  std::function<std::optional<ParamIssue>(const ParamSet&)> check;

  bool is_source() const { return inputs.empty(); }
  // Whether the node is called on the flush frame, given its inputs there (spec order): when it
  // asked for it (`flush`), or when it has something to work on: every required input non-empty
  // and at least one input.
  bool runs_on_flush(const Packet* const* inputs) const;
  const ParamSpec* find_param(std::string_view n) const;
  int input_index(std::string_view n) const;   // -1 when absent
  int output_index(std::string_view n) const;  // -1 when absent
};

// The checked values of one node's parameters, in spec order.
class ParamSet {
 public:
  ParamSet(const NodeSpec* spec, std::vector<ParamValue> values)
      : spec_(spec), values_(std::move(values)) {}
  const NodeSpec& spec() const { return *spec_; }
  const std::vector<ParamValue>& values() const { return values_; }
  // Applies every value to a Params struct through the spec's setters.
  void apply(void* params) const;

 private:
  const NodeSpec* spec_;
  std::vector<ParamValue> values_;
};

// What a node may use at open(): who it is and where its files go.
struct NodeEnv {
  std::string node_id;
  std::filesystem::path out_dir;  // the run's output folder (created before open)
  // Resolves a relative output path under out_dir and creates its parent folder.
  std::filesystem::path output_path(const std::string& p) const;
};

// The corrupt inputs one node met in a run (a truncated JPEG, an undecodable video frame, a depth
// image of the wrong size or type; see ProcessContext::corrupt_input): counted, the first few
// named in the run summary. With `strict` (--strict) each one is an error instead.
class CorruptInputs {
 public:
  static constexpr size_t kExamples = 3;
  explicit CorruptInputs(bool strict = false) : strict_(strict) {}
  // Counts `what`; throws RuntimeError when strict.
  void add(const std::string& what);
  uint64_t count() const;
  std::vector<std::string> examples() const;  // the first kExamples, in the order met

 private:
  bool strict_;
  mutable std::mutex mu_;
  uint64_t count_ = 0;
  std::vector<std::string> examples_;
};

// One frame's view of a node's ports, given to process().
class ProcessContext {
 public:
  // `owned`: per input, the packet this node may take (see take()), or null; null = none.
  ProcessContext(const NodeSpec& spec, const Timestamp& ts, const Packet* const* inputs,
                 Packet* outputs, Packet* const* owned = nullptr)
      : spec_(spec), ts_(ts), inputs_(inputs), outputs_(outputs), owned_(owned) {}

  int64_t frame() const { return ts_.frame; }
  const Timestamp& timestamp() const { return ts_; }
  // The flush frame after the last one (only for graphs with a NodeSpec::flush node).
  bool flushing() const { return ts_.end_of_stream; }

  const Packet& input(std::string_view port) const { return *inputs_[input_slot(port)]; }
  const Packet& input(int index) const { return *inputs_[index]; }
  // The value, or nullptr when the packet is empty; throws when it holds another type.
  template <class T>
  const T* get(std::string_view port) const {
    return input(port).get_if<T>();
  }
  // The value; throws RuntimeError naming the port when the packet is empty.
  template <class T>
  const T& require(std::string_view port) const {
    const T* v = get<T>(port);
    if (!v) throw RuntimeError("input '" + std::string(port) + "' is empty");
    return *v;
  }

  // The input's value moved out of its packet, with no copy, when nothing else can see it: the
  // spec marks the input `.takes()`, the graph proves this node the frame's last reader of that
  // output (every other reader is one of its ancestors, and no @prev edge reads it; the
  // scheduler checks at start) and no other packet shares the value. Else nullopt, and the caller
  // copies. Afterwards the input is empty (references to its value dangle).
  template <class T>
  std::optional<T> take(std::string_view port) {
    const int i = input_slot(port);
    Packet* p = owned_ ? owned_[i] : nullptr;
    if (p == nullptr || !p->sole_owner() || !p->holds<T>()) return std::nullopt;
    return p->release<T>();
  }

  void emit(std::string_view port, Packet p) { outputs_[output_slot(port)] = std::move(p); }
  template <class T>
  void emit(std::string_view port, T value) {
    outputs_[output_slot(port)] = Packet::make(std::move(value), ts_);
  }
  void emit_empty(std::string_view port) { outputs_[output_slot(port)] = Packet::empty(ts_); }

  // Sources only: there is no frame `frame()`; the stream has ended.
  void end_of_stream() { end_of_stream_ = true; }
  bool ended() const { return end_of_stream_; }
  // Sources only: the time within the stream of this frame (seconds).
  void set_media_time(double s) { ts_.media_time_s = s; }
  // Sources only: whether the run is stopping (Ctrl-C, an error elsewhere). A source that waits
  // for its next frame (a paced or live one) waits with wait_until(), which returns false as
  // soon as the run stops (within 10 ms), so a stop never waits for the next frame.
  bool stopping() const { return stop_ && stop_->load(std::memory_order_relaxed); }
  bool wait_until(std::chrono::steady_clock::time_point t) const;
  // The scheduler's stop flag (null in a NodeRunner: never stopping).
  void set_stop_flag(const std::atomic<bool>* stop) { stop_ = stop; }

  // Reports an input of this frame the node found corrupt and left out or used only in part:
  // `what` names it and why ("frames/0007.jpg: truncated JPEG (no end-of-image marker)"). It is
  // counted and named in the run summary, and the run goes on; under --strict it throws
  // RuntimeError, an error of this node like any other. Never silent, never a crash.
  void corrupt_input(const std::string& what);
  // Where corrupt_input() counts (the scheduler's per-node record; null: it throws, as strict).
  void set_corrupt_inputs(CorruptInputs* c) { corrupt_ = c; }

 private:
  // Inline: every emit() looks its port up by name, and a call into the library costs more than
  // comparing a few short strings.
  int input_slot(std::string_view port) const {
    for (size_t i = 0; i < spec_.inputs.size(); ++i)
      if (spec_.inputs[i].name == port) return static_cast<int>(i);
    no_port("input", port);
  }
  int output_slot(std::string_view port) const {
    for (size_t i = 0; i < spec_.outputs.size(); ++i)
      if (spec_.outputs[i].name == port) return static_cast<int>(i);
    no_port("output", port);
  }
  [[noreturn]] void no_port(const char* kind, std::string_view port) const;

  const NodeSpec& spec_;
  Timestamp ts_;
  const Packet* const* inputs_;
  Packet* outputs_;
  Packet* const* owned_;
  bool end_of_stream_ = false;
  const std::atomic<bool>* stop_ = nullptr;
  CorruptInputs* corrupt_ = nullptr;
};

class Node {
 public:
  virtual ~Node() = default;
  // Acquires resources (files, devices, lookup tables). Throws on failure.
  virtual void open(const NodeEnv&) {}
  // One frame. Outputs not emitted become empty packets.
  virtual void process(ProcessContext& ctx) = 0;
  // Flushes and releases. Called once after the last frame, also after an error.
  virtual void close() {}
  // Forgets per-stream state (filters, trackers, counters) before a new stream.
  virtual void reset() {}
  // Sources only: a live device whose frames keep coming whether or not we are ready.
  virtual bool live() const { return false; }
  // Sources only: how many frames the stream has, when known (for progress and ETA).
  virtual int64_t expected_frames() const { return -1; }
};

// Builds a NodeSpec for node class N, whose nested `Params` struct holds its parameters.
template <class N>
class SpecBuilder {
 public:
  using Params = typename N::Params;

  SpecBuilder(std::string name, std::string stage) {
    spec_.name = std::move(name);
    spec_.stage = std::move(stage);
  }
  SpecBuilder& summary(std::string s) { return set(spec_.summary, std::move(s)); }
  SpecBuilder& reference(std::string s) { return set(spec_.reference, std::move(s)); }
  SpecBuilder& example(std::string s) { return set(spec_.example, std::move(s)); }
  SpecBuilder& parallel() {
    spec_.concurrency = Concurrency::parallel;
    return *this;
  }
  // Asks for the flush frame at the end of the stream (see NodeSpec::flush).
  SpecBuilder& flush_at_end() {
    spec_.flush = true;
    return *this;
  }
  // `formats`: for a Mat port, the image formats it accepts (PortSpec::formats; {} = any).
  template <class T>
  SpecBuilder& input(std::string name, std::string doc, std::vector<std::string> formats = {}) {
    spec_.inputs.push_back({std::move(name), type_name<T>(), std::move(doc), "", false, false,
                            type_ops<T>().to_json != nullptr, std::move(formats)});
    return *this;
  }
  // An input that may be left unconnected in the graph file; it is then always empty.
  template <class T>
  SpecBuilder& optional_input(std::string name, std::string doc,
                              std::vector<std::string> formats = {}) {
    spec_.inputs.push_back({std::move(name), type_name<T>(), std::move(doc), "", true, false,
                            type_ops<T>().to_json != nullptr, std::move(formats)});
    return *this;
  }
  // `formats`: for a Mat port, the image formats it emits ({} = not declared).
  template <class T>
  SpecBuilder& output(std::string name, std::string doc, std::vector<std::string> formats = {}) {
    spec_.outputs.push_back({std::move(name), type_name<T>(), std::move(doc), "", false, false,
                             type_ops<T>().to_json != nullptr, std::move(formats)});
    return *this;
  }
  // Input `name` (declared before) may be taken: process() may move its value out, e.g. to draw
  // into an image instead of drawing into a copy (ProcessContext::take, writable_mat).
  SpecBuilder& takes(std::string_view name) {
    for (PortSpec& p : spec_.inputs)
      if (p.name == name) {
        p.takes = true;
        return *this;
      }
    throw std::logic_error("SpecBuilder::takes: no input '" + std::string(name) + "'");
  }
  // An output whose type is whatever is connected to input `like_input`.
  SpecBuilder& output_like(std::string name, std::string like_input, std::string doc) {
    spec_.outputs.push_back({std::move(name), "any", std::move(doc), std::move(like_input)});
    return *this;
  }
  // A numeric, boolean or list parameter; min/max are inclusive and optional.
  template <class F>
  SpecBuilder& param(F Params::*field, std::string name, std::string doc,
                     std::optional<double> min = std::nullopt,
                     std::optional<double> max = std::nullopt) {
    ParamSpec& p = add(field, std::move(name), std::move(doc));
    p.min = min;
    p.max = max;
    return *this;
  }
  // A string parameter restricted to `choices`.
  SpecBuilder& choice(std::string Params::*field, std::string name, std::string doc,
                      std::vector<std::string> choices) {
    add(field, std::move(name), std::move(doc)).choices = std::move(choices);
    return *this;
  }
  // A string parameter naming a file: input paths are read as given (after ${VAR} expansion),
  // output paths resolve under the run's output folder.
  SpecBuilder& path(std::string Params::*field, std::string name, std::string doc, PathRole role) {
    add(field, std::move(name), std::move(doc)).path = role;
    return *this;
  }

  // A check of the parameter values, run by `validate` after every value passed its range: returns
  // the parameter that is wrong and why, or nullopt. Errors found here are graph errors (exit 2)
  // with the value's location, instead of a failure at open().
  // Called more than once, each adds a rule; they run in order and the first issue is reported.
  SpecBuilder& check(std::function<std::optional<ParamIssue>(const Params&)> fn) {
    spec_.check = [before = std::move(spec_.check), fn = std::move(fn)](const ParamSet& values) {
      if (before)
        if (auto issue = before(values)) return issue;
      Params p{};
      values.apply(&p);
      return fn(p);
    };
    return *this;
  }

  NodeSpec build() {
    spec_.factory = [](const ParamSet& values) -> std::unique_ptr<Node> {
      Params p{};
      values.apply(&p);
      if constexpr (std::is_constructible_v<N, const Params&>)
        return std::make_unique<N>(p);
      else
        return std::make_unique<N>();
    };
    return spec_;
  }

 private:
  template <class T>
  SpecBuilder& set(T& field, T value) {
    field = std::move(value);
    return *this;
  }
  // Not inlined: GCC 12, inlining the moved strings into a long builder chain, reports a false
  // -Wfree-nonheap-object in std::string's deallocation (and the specs are built once).
  template <class F>
  [[gnu::noinline]] ParamSpec& add(F Params::*field, std::string name, std::string doc) {
    using Traits = ParamTraits<F>;
    ParamSpec p;
    p.name = std::move(name);
    p.kind = Traits::kind;
    p.default_value = Traits::to(Params{}.*field);
    p.doc = std::move(doc);
    p.set = [field](void* params, const ParamValue& v) {
      static_cast<Params*>(params)->*field = Traits::from(v);
    };
    spec_.params.push_back(std::move(p));
    return spec_.params.back();
  }

  NodeSpec spec_;
};

// For nodes without parameters.
struct NoParams {};

}  // namespace hf
