// The scheduler's internals, shared by its three parts (internal to core/, not installed):
//   scheduler_wiring.cpp  the runtime nodes and the tbb::flow graph they are wired into;
//   scheduler_sources.cpp sources: admission with credits, pumps, live capture threads;
//   scheduler.cpp         running a node on a frame, completing frames, the run and its report.
// How a frame moves (details in core/README.md):
//   source pump --Msg--> [gate] --> worker --Msg--> successors ...
// A Msg is a shared FrameState: one packet slot per output port of the graph, a per-node count
// of arrivals still missing, and a count of nodes still to run. A gate forwards a frame once
// every predecessor (and @prev producer) has delivered it. A serial worker processes frames in
// index order, holding back early arrivals (tbb::flow itself does not keep arrival order). Sources
// run as serial pumps fed with credits: a source starts with `max_in_flight` credits, spends one
// per frame, and gets it back when that frame has passed every node, so no queue can hold more than
// max_in_flight frames and nothing is ever lost (overflow: block). Live sources capture on their
// own thread into a ring of `queue_capacity` frames and drop the oldest when the graph is behind.
#pragma once

#include "core/scheduler.hpp"

#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/spin_mutex.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <thread>

namespace hf {
namespace flow = tbb::flow;

namespace sched {

constexpr int kMaxPorts = 32;
constexpr int kMaxSources = 64;
// A clock read costs 20-25 ns on the VMs we run on (rdtsc is intercepted), as much as a
// pass-through node. A node whose last kCheapStreak timed calls each took under kCheapNs is timed
// on every kSampleStride-th call only; one timed call at or above kCheapNs makes it timed on every
// call again. Nodes doing real work are thus timed on every call, and their max is exact.
constexpr int64_t kCheapNs = 2000;
constexpr int kCheapStreak = 16;
constexpr uint32_t kSampleStride = 8;
inline const Packet kEmptyPacket;

class FramePool;

struct FrameState {
  Timestamp ts;
  std::vector<Packet> slots;
  std::unique_ptr<std::atomic<int>[]> pending;  // per node: arrivals still missing
  std::unique_ptr<int64_t[]> ready_ns;          // per node: when it became ready
  std::vector<char> admitted;                   // per source (under the frames mutex)
  std::atomic<int> remaining{0};                // sinks still to run (see Impl::n_sinks)
  std::atomic<int> refs{0};
  FramePool* pool = nullptr;
};

// Frame states are recycled, not freed: a frame costs no allocation once the pool is warm.
class FramePool {
 public:
  FrameState* acquire();
  void recycle(FrameState* s);

 private:
  tbb::spin_mutex mu_;  // held for a push or pop: spinning beats a futex sleep across cores
  std::vector<std::unique_ptr<FrameState>> all_;
  std::vector<FrameState*> free_;
};

// A counted reference to a FrameState, the message every flow edge carries.
class FrameRef {
 public:
  FrameRef() = default;
  explicit FrameRef(FrameState* s) : s_(s) { s_->refs.fetch_add(1, std::memory_order_relaxed); }
  FrameRef(const FrameRef& o) : s_(o.s_) {
    if (s_) s_->refs.fetch_add(1, std::memory_order_relaxed);
  }
  FrameRef(FrameRef&& o) noexcept : s_(std::exchange(o.s_, nullptr)) {}
  FrameRef& operator=(FrameRef o) noexcept {
    std::swap(s_, o.s_);
    return *this;
  }
  ~FrameRef() {
    if (s_ && s_->refs.fetch_sub(1, std::memory_order_acq_rel) == 1) s_->pool->recycle(s_);
  }
  FrameState* operator->() const { return s_; }
  FrameState& operator*() const { return *s_; }
  explicit operator bool() const { return s_ != nullptr; }

 private:
  FrameState* s_ = nullptr;
};

using Msg = FrameRef;

// The frames in flight by index: a ring of cells at frame % capacity, doubled when a new frame's
// cell still holds a live one (the span of live frames is not bounded by the credits: a frame can
// wait in a parallel node while later ones finish). Unlike a hash map it allocates nothing per
// frame once warm. Used under Impl::frames_mu.
class FrameTable {
 public:
  void reset(size_t capacity) {
    cells_.assign(std::bit_ceil(std::max<size_t>(capacity, 8)), Msg());
  }
  Msg* find(int64_t f) {
    Msg& c = cell(f);
    return c && c->ts.frame == f ? &c : nullptr;
  }
  // `m`'s timestamp must be set: it is the frame's key.
  Msg& insert(Msg m) {
    while (cell(m->ts.frame)) grow();
    Msg& c = cell(m->ts.frame);
    c = std::move(m);
    return c;
  }
  // Takes the frame out (the caller drops the reference outside the lock).
  Msg take(int64_t f) {
    Msg* c = find(f);
    return c ? std::exchange(*c, Msg()) : Msg();
  }
  template <class F>
  void for_each(F&& fn) {
    for (Msg& c : cells_)
      if (c) fn(c);
  }

 private:
  Msg& cell(int64_t f) { return cells_[static_cast<uint64_t>(f) & (cells_.size() - 1)]; }
  void grow() {
    std::vector<Msg> old = std::move(cells_);
    cells_.assign(old.size() * 2, Msg());
    for (Msg& c : old)
      if (c) {
        Msg& to = cell(c->ts.frame);  // first: `a = std::move(c)` evaluates the right side first
        to = std::move(c);
      }
  }
  std::vector<Msg> cells_ = std::vector<Msg>(8);
};

// A parallel node's call count, one counter per worker slot on its own cache line, so counting a
// call is a plain store, not a locked instruction. Folded into RtNode::calls after each run.
struct alignas(64) SlotCounter {
  std::atomic<uint64_t> n{0};
};
using Credits = int;  // a source pump's message: credits returned (0 = "a live frame arrived")

// Workers are function_nodes: they hand their output on by task bypass, the cheapest hop. A serial
// worker that holds a frame back (it came early) returns an empty Msg, which every receiver
// ignores.
using Worker = flow::function_node<Msg, Msg>;
using ParallelWorker = flow::function_node<Msg, Msg>;
using Gate = flow::multifunction_node<Msg, std::tuple<Msg>, flow::lightweight>;
using Pump = flow::multifunction_node<Credits, std::tuple<Msg>>;

struct LiveFrame {
  Timestamp ts;
  std::vector<Packet> outputs;
};

struct RtNode {
  const ValidNode* cfg = nullptr;
  std::unique_ptr<Node> node;
  int index = 0;
  bool source = false;
  std::vector<int> input_slots;  // -1: unconnected optional input
  std::vector<int> preds;        // the nodes it reads in the same frame (not @prev), ascending
  // Per input, whether process() may take its packet (ProcessContext::take): the spec says the
  // node takes it and grant_takes() proved it the frame's last reader. Empty: none.
  std::vector<char> owns;
  int out_base = 0, n_out = 0;
  int deps = 0;
  bool gated = false, serial = false, sink = true;
  int drop_capacity = 0;  // > 0: drop the oldest frame when more than this many wait
  std::vector<int> direct_succ;
  std::atomic<int> waiting{0};
  std::atomic<uint64_t> calls{0}, drops{0};
  std::unique_ptr<CorruptInputs> corrupt;     // this run's (made at the start of each run)
  std::unique_ptr<SlotCounter[]> slot_calls;  // parallel nodes, during a run: calls per worker
  int n_slot_calls = 0;
  Histogram proc, wait;
  // Timing stride (1 or kSampleStride) and the run of cheap timed calls. Parallel workers update
  // them with plain relaxed stores: a lost update only delays the switch by a call.
  std::atomic<uint32_t> stride{1};
  std::atomic<int> cheap_streak{0};

  std::unique_ptr<Worker> worker;  // serial nodes
  std::unique_ptr<ParallelWorker> parallel_worker;
  // Serial nodes: the receivers of its output, for frames it releases beyond the one it returns.
  std::vector<flow::receiver<Msg>*> receivers;
  // Fusion: a parallel node whose only reader is a parallel node with no other input runs that
  // reader in the same task (the hop costs more than a pass-through node). `fused` are the nodes
  // run after this one, in chain order; `fused_into` is the chain's head for its members.
  std::vector<RtNode*> fused;
  RtNode* fused_into = nullptr;
  // Serial nodes: the next frame to process, and early arrivals at frame % size.
  int64_t next_frame = 0;
  std::vector<Msg> early;
  std::unique_ptr<Gate> gate;
  std::unique_ptr<Pump> pump;

  // Source state. The pump is serial, so next/credits/ended are touched by one task at a time.
  int64_t next = 0;
  double last_media_s = 0;  // the media time of the last frame admitted (for the flush frame)
  int credits = 0;
  std::atomic<bool> ended{false};
  bool live = false;
  int max_in_flight = 1, queue_capacity = 2;
  uint64_t admitted = 0;  // frames the source delivered into the graph (not the flush frame)
  std::vector<Packet> scratch;
  std::mutex live_mu;
  std::deque<LiveFrame> ring;
  bool capture_ended = false;
  uint64_t live_dropped = 0;
  std::thread capture;

  flow::receiver<Msg>& entry() {
    if (gate) return *gate;
    return worker_entry();
  }
  flow::receiver<Msg>& worker_entry() {
    if (parallel_worker) return *parallel_worker;
    return *worker;
  }
  flow::sender<Msg>& exit() {
    if (fused_into) return fused_into->exit();
    if (pump) return flow::output_port<0>(*pump);
    if (parallel_worker) return *parallel_worker;
    return *worker;
  }
};

struct PrevEdge {
  int from_node = 0, from_output = 0, to_node = 0, slot = 0;
  std::unique_ptr<Gate> adapter;
  Packet pending;  // the producer's value of frame pending_frame, waiting for frame + 1
  int64_t pending_frame = -1;
};

}  // namespace sched

using namespace sched;  // NOLINT: this header is included by the scheduler's own files only

struct Scheduler::Impl {
  const ValidGraph graph;
  RunOptions opts;
  std::vector<std::unique_ptr<RtNode>> nodes;
  std::vector<int> sources;
  std::vector<std::unique_ptr<PrevEdge>> prev_edges;
  int n_slots = 0, n_workers = 0, threads = 1;
  // A frame is done when every sink (a node no other node reads, @prev aside) has run: each other
  // node has run before its successors start, so counting sinks alone needs one atomic per sink,
  // not one per node.
  int n_sinks = 0;
  // A node asked for the flush frame (NodeSpec::flush) and there is one source to end it.
  bool flush = false;
  bool opened = false, closed = false;

  // Held for a few hundred ns per admission and completion (never across a node call): a spin
  // lock, so two workers meeting here do not sleep in the kernel.
  tbb::spin_mutex frames_mu;
  FramePool pool;  // before `frames`: references must die before the pool
  // Frames in flight by index. Credits bound how many are alive, but not their span: a frame can
  // wait in a parallel node while later ones finish, so this is a map, not a ring.
  FrameTable frames;
  int live_frames = 0;
  // The first frame not to admit. Written under frames_mu; pumps also read it without the lock.
  std::atomic<int64_t> end_frame{LLONG_MAX};
  int max_seen_in_flight = 0;

  std::atomic<bool> stop{false};
  std::atomic<int64_t> error_frame{LLONG_MAX};
  std::mutex error_mu;
  std::string error, error_node;

  std::atomic<int64_t> done{0}, measured{0};
  int64_t start_ns = 0, measure_start_ns = 0, end_ns = 0;
  Histogram latency;
  std::unique_ptr<Tracer> tracer;
  flow::graph* g = nullptr;

  Impl(const ValidGraph& gr, RunOptions o) : graph(gr), opts(std::move(o)) {}

  Msg* find_frame(int64_t f) { return frames.find(f); }
  void build_runtime();
  void fuse_chains();
  void grant_takes();
  void wire(flow::graph& fg);
  void unwire();
  void connect(RtNode& from, flow::receiver<Msg>& to);
  void on_error(const RtNode& n, int64_t frame, const std::string& what);
  Msg admit(RtNode& s, const Timestamp& ts, std::vector<Packet>& outs, int64_t ready_ns);
  void end_source(RtNode& s, Pump::output_ports_type& ports);
  void pump_body(RtNode& s, Credits c, Pump::output_ports_type& ports);
  void capture_loop(RtNode& s);
  void run_node(RtNode& n, const Msg& st);
  void complete(FrameState& st);
  void record(RtNode& n, int64_t frame, int64_t t0, int64_t t1, int track);
  RunReport report() const;
};

}  // namespace hf
