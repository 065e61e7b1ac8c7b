// Graph.run(): the graph, with one more node, runs on a thread of its own (without the GIL)
// while Python iterates over its frames.
//
// The extra node is a python_tap: a serial sink reading every tapped output. Being serial it
// sees the frames in index order, and the scheduler holds frames that reach it early (with
// their credits), so it is the natural place to hand frames over: it queues each frame's
// packets for __next__ (which converts them: an image becomes a read-only numpy view of the
// packet's pixels) and, when kAhead frames are queued and Python has not read them, waits.
// That wait holds the frame's credit, so the sources stop and memory stays flat however slow
// the loop body is; the other workers are free meanwhile (the frame it holds is the next one
// in order, so nothing else needs it). Being a reader, the tap also keeps later nodes from
// taking (moving out) a tapped value.
//
// Leaving the loop early (break, an exception, KeyboardInterrupt) or close() stops the sources,
// lets the frames in flight drain (the tap drops them), closes every node (outputs renamed into
// place) and joins the thread.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include "core/registry.hpp"
#include "python/src/convert.hpp"
#include "python/src/module.hpp"

namespace hf::py_api {
namespace {

constexpr size_t kAhead = 4;
constexpr int kMaxTaps = 32;  // the tap node's inputs (the scheduler's port limit)
constexpr const char* kTapType = "python_tap";

struct Frame {
  Timestamp ts;
  std::vector<Packet> packets;
};

class Run;

// Runs by channel, for the tap nodes to find theirs at open().
std::mutex g_channels_mu;
std::map<int64_t, Run*> g_channels;
int64_t g_next_channel = 1;

struct TapParams {
  int64_t channel = 0;
  int64_t taps = 0;
};

class TapNode final : public Node {
 public:
  using Params = TapParams;
  static NodeSpec spec() {
    SpecBuilder<TapNode> b(kTapType, "python");
    b.summary("Hands the frames of a graph run from Python to its loop (added by Graph.run).")
        .param(&Params::channel, "channel", "the run it belongs to", 1, 1e15)
        .param(&Params::taps, "taps", "how many inputs are connected", 0, kMaxTaps);
    for (int i = 0; i < kMaxTaps; ++i)
      b.optional_input<AnyType>("in" + std::to_string(i), "a tapped output");
    return b.build();
  }
  explicit TapNode(const Params& p) : p_(p) {}
  void open(const NodeEnv&) override;
  void process(ProcessContext& ctx) override;

 private:
  Params p_;
  Run* run_ = nullptr;
};
HF_REGISTER_NODE(TapNode)

class Run {
 public:
  Run(const ValidGraph& g, RunOptions o, std::vector<std::string> taps, int64_t channel)
      : taps_(std::move(taps)), channel_(channel) {
    {
      std::lock_guard lock(g_channels_mu);
      g_channels[channel_] = this;
    }
    sched_ = std::make_unique<Scheduler>(g, std::move(o));
    thread_ = std::thread([this] { body(); });
  }
  ~Run() {
    {
      py::gil_scoped_release nogil;  // a Python node may need the GIL to finish its frame
      stop();
    }
    std::lock_guard lock(g_channels_mu);
    g_channels.erase(channel_);
  }
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  // The tap node's frame; waits while kAhead frames wait for Python.
  void deliver(const Timestamp& ts, std::vector<Packet>&& packets) {
    std::unique_lock lock(mu_);
    space_.wait(lock, [&] { return closing_ || ready_.size() < kAhead; });
    if (closing_) return;  // nobody will read it
    ready_.push_back(Frame{ts, std::move(packets)});
    items_.notify_all();
  }

  py::object next() {
    std::optional<Frame> f;
    bool interrupted = false;
    {
      py::gil_scoped_release nogil;
      std::unique_lock lock(mu_);
      for (;;) {
        if (!ready_.empty() && !closing_) {
          f = std::move(ready_.front());
          ready_.pop_front();
          space_.notify_all();
          break;
        }
        if (finished_ || closing_) break;
        if (!items_.wait_for(lock, std::chrono::milliseconds(50),
                             [&] { return closing_ || finished_ || !ready_.empty(); })) {
          lock.unlock();
          {
            py::gil_scoped_acquire gil;  // Ctrl-C reaches Python only when it runs
            interrupted = PyErr_CheckSignals() != 0;
          }
          lock.lock();
          if (interrupted) break;
        }
      }
    }
    if (interrupted) {
      close();
      throw py::error_already_set();  // KeyboardInterrupt (or what the signal handler raised)
    }
    if (!f) {
      finish();
      throw py::stop_iteration();
    }
    return to_item(*f);
  }

  // Stops the graph and waits until every node is closed; frames not yet read are dropped.
  void close() {
    py::gil_scoped_release nogil;
    stop();
  }

  // After the end (or close()): the run report, as `handflow bench` writes it.
  py::object report() const {
    if (!joined_) return py::none();
    return json_to_python(report_.to_json());
  }

 private:
  void body() {
    try {
      report_ = sched_->run();
    } catch (const std::exception& e) {
      open_error_ = e.what();  // a node could not open
    }
    close_errors_ = sched_->close();
    std::lock_guard lock(mu_);
    finished_ = true;
    items_.notify_all();
  }

  // Without the GIL.
  void stop() {
    {
      std::lock_guard lock(mu_);
      closing_ = true;
      ready_.clear();
      space_.notify_all();
      items_.notify_all();
    }
    if (sched_) sched_->request_stop();
    if (thread_.joinable()) thread_.join();
    joined_ = true;
  }

  // The end of the loop: the thread is done; raises the run's error, if any.
  void finish() {
    close();
    if (raised_) return;
    raised_ = true;
    std::string error = report_.error;
    std::string node = report_.error_node;
    int64_t frame = report_.error_frame;
    if (error.empty() && !open_error_.empty()) {
      error = open_error_;  // "node 'x' (type) cannot open: ..."
      if (error.rfind("node '", 0) == 0) node = error.substr(6, error.find('\'', 6) - 6);
      frame = -1;
    }
    if (!close_errors_.empty()) error += (error.empty() ? "" : "\n") + close_errors_;
    if (!error.empty()) raise_node_error(error, node, frame, python_error_of(sched_->node(node)));
  }

  py::object to_item(const Frame& f) const {
    py::dict d;
    d["frame"] = f.ts.frame;
    d["t"] = f.ts.media_time_s;
    d["capture_ns"] = f.ts.capture_ns;
    d["end_of_stream"] = f.ts.end_of_stream;
    for (size_t i = 0; i < taps_.size(); ++i) d[py::str(taps_[i])] = to_python(f.packets[i]);
    return d;
  }

  const std::vector<std::string> taps_;
  const int64_t channel_;
  std::unique_ptr<Scheduler> sched_;
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable items_, space_;
  std::deque<Frame> ready_;
  bool finished_ = false, closing_ = false, joined_ = false, raised_ = false;
  RunReport report_;
  std::string open_error_, close_errors_;
};

void TapNode::open(const NodeEnv&) {
  std::lock_guard lock(g_channels_mu);
  const auto it = g_channels.find(p_.channel);
  if (it == g_channels.end())
    throw RuntimeError("no Python run on channel " + std::to_string(p_.channel) +
                       " (a python_tap node is added by Graph.run, not written in a graph)");
  run_ = it->second;
}

void TapNode::process(ProcessContext& ctx) {
  std::vector<Packet> packets;
  packets.reserve(static_cast<size_t>(p_.taps));
  for (int i = 0; i < p_.taps; ++i) packets.push_back(ctx.input(i));
  run_->deliver(ctx.timestamp(), std::move(packets));
}

// "node.port" of the graph, or GraphError saying what is wrong with it.
void check_tap(const ValidGraph& g, const std::string& tap) {
  const auto dot = tap.find('.');
  const int i = dot == std::string::npos ? -1 : g.find(tap.substr(0, dot));
  if (i < 0) {
    std::string ids;
    for (const auto& n : g.nodes) ids += (ids.empty() ? "" : ", ") + n.id;
    throw ConfigError("tap '" + tap + "': " +
                      (dot == std::string::npos ? std::string("expected node.port")
                                                : "no node '" + tap.substr(0, dot) + "'") +
                      " in graph '" + g.name + "'; its nodes are: " + ids);
  }
  const NodeSpec& spec = *g.nodes[i].spec;
  if (spec.output_index(tap.substr(dot + 1)) < 0) {
    std::string outs;
    for (const auto& p : spec.outputs) outs += (outs.empty() ? "" : ", ") + p.name;
    throw ConfigError("tap '" + tap + "': node '" + g.nodes[i].id + "' (" + spec.name +
                      ") has no output '" + tap.substr(dot + 1) +
                      "'; its outputs are: " + (outs.empty() ? "none" : outs));
  }
}

}  // namespace

py::object start_run(const GraphConfig& config, const ValidGraph& valid, RunOptions options,
                     const std::vector<std::string>& taps) {
  if (taps.size() > static_cast<size_t>(kMaxTaps))
    throw py::value_error("run: at most " + std::to_string(kMaxTaps) + " taps, got " +
                          std::to_string(taps.size()));
  for (const auto& t : taps) check_tap(valid, t);
  int64_t channel = 0;
  {
    std::lock_guard lock(g_channels_mu);
    channel = g_next_channel++;
  }
  GraphConfig g = config;
  std::string id = "python_tap";
  while (valid.find(id) >= 0) id += "_";
  NodeConfig tap;
  tap.id = id;
  tap.type = kTapType;
  tap.location = tap.type_location = "Graph.run(tap=...)";
  tap.params = {{"channel", {std::to_string(channel), tap.location}},
                {"taps", {std::to_string(taps.size()), tap.location}}};
  // Without taps the node still reads something, so that it sees every frame: a source's first
  // output (taps=0: it hands over the timestamps only).
  std::vector<std::string> reads = taps;
  if (reads.empty())
    for (const ValidNode& n : valid.nodes)
      if (n.spec->is_source() && !n.spec->outputs.empty()) {
        reads.push_back(n.id + "." + n.spec->outputs[0].name);
        break;
      }
  for (size_t i = 0; i < reads.size(); ++i) {
    InputConfig in;
    in.port = "in" + std::to_string(i);
    in.location = tap.location + ": " + reads[i];
    const auto dot = reads[i].find('.');
    in.from_node = reads[i].substr(0, dot);
    in.from_port = reads[i].substr(dot + 1);
    tap.inputs.push_back(std::move(in));
  }
  g.nodes.push_back(std::move(tap));
  const ValidGraph with_tap = validate(g, Registry::global());
  return py::cast(std::make_unique<Run>(with_tap, std::move(options), taps, channel));
}

void bind_run(py::module_& m) {
  py::class_<Run>(m, "Run",
                  "The frames of a running graph (Graph.run): iterate, or use as a context "
                  "manager so the graph stops and its nodes close when the block ends.")
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", &Run::next)
      .def("close", &Run::close, "Stops the graph, closes every node and waits for it.")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__",
           [](Run& r, py::args) {
             r.close();
             return false;
           })
      .def_property_readonly("report", &Run::report,
                             "The run report (as handflow.bench returns it) once the run ended.");
}

}  // namespace hf::py_api
