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

namespace {

constexpr int kMaxPorts = 32;
constexpr int kMaxSources = 64;
// A clock read costs 20-25 ns on the VMs we run on (rdtsc is intercepted), as much as a
// pass-through node. A node whose last kCheapStreak timed calls each took under kCheapNs is timed
// on every kSampleStride-th call only; one timed call at or above kCheapNs makes it timed on every
// call again. Nodes doing real work are thus timed on every call, and their max is exact.
constexpr int64_t kCheapNs = 2000;
constexpr int kCheapStreak = 16;
constexpr uint32_t kSampleStride = 8;
const Packet kEmptyPacket;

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

FrameState* FramePool::acquire() {
  std::lock_guard lock(mu_);
  if (free_.empty()) {
    all_.push_back(std::make_unique<FrameState>());
    all_.back()->pool = this;
    return all_.back().get();
  }
  FrameState* s = free_.back();
  free_.pop_back();
  return s;
}

void FramePool::recycle(FrameState* s) {
  for (auto& p : s->slots) p = Packet();  // release payloads now, not at reuse
  std::lock_guard lock(mu_);
  free_.push_back(s);
}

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
  uint64_t admitted = 0;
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

}  // namespace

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
  std::string error;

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

void Scheduler::Impl::build_runtime() {
  const int n = static_cast<int>(graph.nodes.size());
  for (int i = 0; i < n; ++i) {
    auto rt = std::make_unique<RtNode>();
    rt->cfg = &graph.nodes[i];
    rt->index = i;
    rt->source = rt->cfg->spec->is_source();
    rt->out_base = n_slots;
    rt->n_out = static_cast<int>(rt->cfg->spec->outputs.size());
    if (rt->n_out > kMaxPorts || static_cast<int>(rt->cfg->spec->inputs.size()) > kMaxPorts)
      throw ConfigError(graph.file, "node '" + rt->cfg->id + "' has more than 32 ports");
    n_slots += rt->n_out;
    if (rt->source)
      sources.push_back(i);
    else
      ++n_workers;
    nodes.push_back(std::move(rt));
  }
  // With several sources the ends do not meet at one frame: no flush frame (core/README.md).
  flush = sources.size() == 1 && std::any_of(nodes.begin(), nodes.end(),
                                             [](const auto& n) { return n->cfg->spec->flush; });
  if (sources.empty())
    throw ConfigError(graph.file, "graph '" + graph.name + "' has no source node");
  if (sources.size() > kMaxSources)
    throw ConfigError(graph.file, "graph '" + graph.name + "' has more than 64 sources");
  if (n_workers == 0)
    throw ConfigError(graph.file, "graph '" + graph.name + "' has only sources; add a sink");
  for (auto& rt : nodes) {
    std::set<int> preds;
    for (const ValidInput& in : rt->cfg->inputs) {
      if (in.from_node < 0) {
        rt->input_slots.push_back(-1);
      } else if (in.prev) {
        auto e = std::make_unique<PrevEdge>();
        e->from_node = in.from_node;
        e->from_output = in.from_output;
        e->to_node = rt->index;
        e->slot = n_slots++;
        rt->input_slots.push_back(e->slot);
        prev_edges.push_back(std::move(e));
        ++rt->deps;
      } else {
        rt->input_slots.push_back(nodes[in.from_node]->out_base + in.from_output);
        preds.insert(in.from_node);
      }
      if (in.overflow == Overflow::drop_oldest)
        rt->drop_capacity =
            rt->drop_capacity ? std::min(rt->drop_capacity, in.capacity) : in.capacity;
    }
    rt->preds.assign(preds.begin(), preds.end());
    rt->deps += static_cast<int>(preds.size());
    for (int p : preds) nodes[p]->sink = false;
    rt->gated = rt->deps > 1 || rt->drop_capacity > 0;
    if (!rt->gated)
      for (int p : preds) nodes[p]->direct_succ.push_back(rt->index);
    // oneTBB does not keep arrival order between nodes (a bypassed task can wait in a deque while
    // newer ones run), even from one serial node to the next, so serial nodes reorder themselves.
    rt->serial = !rt->source && rt->cfg->spec->concurrency == Concurrency::serial;
    if (rt->source) {
      rt->max_in_flight = rt->cfg->max_in_flight;
      rt->queue_capacity = rt->cfg->queue_capacity;
    }
  }
  for (auto& rt : nodes)
    if (!rt->source && rt->sink) ++n_sinks;
  fuse_chains();
  grant_takes();
}

// A node may take an input (NodeSpec: PortSpec::takes) when it is surely that output's last
// reader in every frame: each other same-frame reader is one of its ancestors (so it finished
// before this node started), no @prev edge reads the output (its adapter copies the value into
// the next frame at some point after the producer ran), and the node reads it on no other input.
// Whether anything else still shares the value is checked per frame (Packet::sole_owner).
void Scheduler::Impl::grant_takes() {
  const int n = static_cast<int>(nodes.size());
  std::vector<std::vector<int>> readers(n_slots);  // same-frame readers of each output slot
  for (auto& rt : nodes)
    for (size_t i = 0; i < rt->cfg->inputs.size(); ++i) {
      const ValidInput& in = rt->cfg->inputs[i];
      if (in.from_node >= 0 && !in.prev) readers[rt->input_slots[i]].push_back(rt->index);
    }
  std::vector<char> prev_read(n_slots, 0);
  for (auto& e : prev_edges) prev_read[nodes[e->from_node]->out_base + e->from_output] = 1;
  for (auto& rt : nodes) {
    const auto& ports = rt->cfg->spec->inputs;
    if (std::none_of(ports.begin(), ports.end(), [](const PortSpec& p) { return p.takes; }))
      continue;
    std::vector<char> ancestor(n, 0);  // same-frame ancestors of rt
    std::vector<int> todo = rt->preds;
    while (!todo.empty()) {
      const int a = todo.back();
      todo.pop_back();
      if (ancestor[a]) continue;
      ancestor[a] = 1;
      todo.insert(todo.end(), nodes[a]->preds.begin(), nodes[a]->preds.end());
    }
    rt->owns.assign(ports.size(), 0);
    for (size_t i = 0; i < ports.size(); ++i) {
      const ValidInput& in = rt->cfg->inputs[i];
      if (!ports[i].takes || in.from_node < 0 || in.prev) continue;
      const int slot = rt->input_slots[i];
      int own_reads = 0;
      bool last = !prev_read[slot];
      for (int r : readers[slot]) {
        if (r == rt->index)
          ++own_reads;
        else if (!ancestor[r])
          last = false;
      }
      rt->owns[i] = last && own_reads == 1;
    }
  }
}

void Scheduler::Impl::fuse_chains() {
  const size_t n = nodes.size();
  std::vector<int> readers(n, 0), only_pred(n, -1);
  for (auto& rt : nodes) {
    for (int p : rt->preds) ++readers[p];
    if (rt->preds.size() == 1 && rt->deps == 1) only_pred[rt->index] = rt->preds.front();
  }
  for (auto& e : prev_edges) ++readers[e->from_node];
  auto parallel_worker = [](const RtNode& r) { return !r.source && !r.serial; };
  std::vector<int> child(n, -1);
  for (auto& rt : nodes) {
    const int p = only_pred[rt->index];
    if (p >= 0 && parallel_worker(*rt) && !rt->gated && parallel_worker(*nodes[p]) &&
        readers[p] == 1)
      child[p] = rt->index;
  }
  for (auto& rt : nodes) {
    const int p = only_pred[rt->index];
    if (child[rt->index] < 0 || (p >= 0 && child[p] == rt->index)) continue;  // not a head
    for (int c = child[rt->index]; c >= 0; c = child[c]) {
      rt->fused.push_back(nodes[c].get());
      nodes[c]->fused_into = rt.get();
    }
  }
}

void Scheduler::Impl::wire(flow::graph& fg) {
  for (auto& up : nodes) {
    RtNode& n = *up;
    if (n.source) {
      n.pump = std::make_unique<Pump>(
          fg, flow::serial,
          [this, &n](Credits c, Pump::output_ports_type& ports) { pump_body(n, c, ports); });
      continue;
    }
    if (n.fused_into) continue;  // runs inside its chain head's task
    if (!n.serial) {
      n.parallel_worker =
          std::make_unique<ParallelWorker>(fg, flow::unlimited, [this, &n](const Msg& st) {
            if (!st) return st;
            run_node(n, st);
            for (RtNode* f : n.fused) run_node(*f, st);
            return st;
          });
    } else {
      n.worker = std::make_unique<Worker>(fg, flow::serial, [this, &n](const Msg& st) -> Msg {
        if (!st) return st;
        const size_t mask = n.early.size() - 1;
        if (st->ts.frame != n.next_frame) {  // early: wait for the frames before it
          n.early[static_cast<size_t>(st->ts.frame) & mask] = st;
          return Msg();
        }
        // Release this frame and every early one that now follows it, in order: all but the last
        // by explicit puts, the last as the return value.
        Msg cur = st;
        for (;;) {
          run_node(n, cur);
          Msg& next = n.early[static_cast<size_t>(++n.next_frame) & mask];
          if (!next || next->ts.frame != n.next_frame) return cur;
          for (flow::receiver<Msg>* r : n.receivers) r->try_put(cur);
          cur = std::move(next);
          next = Msg();
        }
      });
    }
    if (n.gated) {
      n.gate =
          std::make_unique<Gate>(fg, flow::unlimited, [&n](Msg st, Gate::output_ports_type& ports) {
            if (!st) return;
            if (st->pending[n.index].fetch_sub(1, std::memory_order_acq_rel) == 1) {
              st->ready_ns[n.index] = now_ns();
              n.waiting.fetch_add(1, std::memory_order_relaxed);
              std::get<0>(ports).try_put(st);
            }
          });
      flow::make_edge(*n.gate, n.worker_entry());
    }
  }
  for (auto& up : nodes) {
    if (up->fused_into) continue;
    for (int p : up->preds) connect(*nodes[p], up->entry());
  }
  for (auto& up : prev_edges) {
    PrevEdge& e = *up;
    e.adapter = std::make_unique<Gate>(
        fg, flow::unlimited, [this, &e](Msg st, Gate::output_ports_type& ports) {
          if (!st) return;
          Msg target;
          const Packet& value = st->slots[nodes[e.from_node]->out_base + e.from_output];
          {
            std::lock_guard lock(frames_mu);
            if (Msg* next = find_frame(st->ts.frame + 1)) {
              target = *next;
              target->slots[e.slot] = value;
            } else if (st->ts.frame + 1 < end_frame) {
              e.pending = value;
              e.pending_frame = st->ts.frame;
            }
          }
          if (target) std::get<0>(ports).try_put(target);
        });
    connect(*nodes[e.from_node], *e.adapter);
    flow::make_edge(*e.adapter, nodes[e.to_node]->entry());
  }
}

// An edge from `from`'s output (its chain head's, when fused) to `to`; a serial worker also keeps
// the receiver for the frames it releases by explicit puts.
void Scheduler::Impl::connect(RtNode& from, flow::receiver<Msg>& to) {
  flow::make_edge(from.exit(), to);
  if (from.serial) from.receivers.push_back(&to);
}

void Scheduler::Impl::unwire() {
  for (auto& e : prev_edges) e->adapter.reset();
  for (auto& n : nodes) {
    n->gate.reset();
    n->worker.reset();
    n->parallel_worker.reset();
    n->receivers.clear();
    n->early.clear();
    n->pump.reset();
  }
}

void Scheduler::Impl::on_error(const RtNode& n, int64_t frame, const std::string& what) {
  {
    std::lock_guard lock(error_mu);
    if (frame < error_frame.load()) {
      error_frame.store(frame);
      error = "node '" + n.cfg->id + "' (" + n.cfg->spec->name + ") failed on frame " +
              std::to_string(frame) + ": " + what;
    }
  }
  stop.store(true);
}

// ready_ns: when the source's outputs were ready (the start of its successors' queue wait).
Msg Scheduler::Impl::admit(RtNode& s, const Timestamp& ts, std::vector<Packet>& outs,
                           int64_t ready_ns) {
  std::lock_guard lock(frames_mu);
  if (ts.frame >= end_frame) return Msg();
  Msg* found = find_frame(ts.frame);
  if (!found) {
    Msg fresh(pool.acquire());
    fresh->ts = ts;
    Msg& slot = frames.insert(std::move(fresh));
    FrameState& st = *slot;
    st.slots.resize(n_slots);
    if (!st.pending) {
      st.pending = std::make_unique<std::atomic<int>[]>(nodes.size());
      st.ready_ns = std::make_unique<int64_t[]>(nodes.size());
    }
    for (size_t i = 0; i < nodes.size(); ++i)
      st.pending[i].store(nodes[i]->deps, std::memory_order_relaxed);
    st.admitted.assign(nodes.size(), 0);
    st.remaining.store(n_sinks, std::memory_order_relaxed);
    for (auto& e : prev_edges) {  // the producer already ran frame - 1 (or there is none)
      if (ts.frame == 0 || e->pending_frame == ts.frame - 1) {
        st.slots[e->slot] = ts.frame == 0 ? Packet::empty(ts) : std::move(e->pending);
        e->pending_frame = -1;
        st.pending[e->to_node].fetch_sub(1, std::memory_order_relaxed);
      }
    }
    max_seen_in_flight = std::max(max_seen_in_flight, ++live_frames);
    if (ts.frame == opts.warmup) measure_start_ns = now_ns();
    found = &slot;
  }
  Msg& st = *found;
  st->admitted[s.index] = 1;
  for (int o = 0; o < s.n_out; ++o) st->slots[s.out_base + o] = std::move(outs[o]);
  for (int d : s.direct_succ) st->ready_ns[d] = ready_ns;
  ++s.admitted;
  return st;
}

void Scheduler::Impl::end_source(RtNode& s, Pump::output_ports_type& ports) {
  if (s.ended.exchange(true)) return;
  std::vector<Msg> orphans;  // frames other sources admitted that this one will never fill
  {
    std::lock_guard lock(frames_mu);
    end_frame = std::min(end_frame.load(), s.next);
    frames.for_each([&](Msg& st) {
      if (st->ts.frame >= s.next && !st->admitted[s.index]) {
        for (int o = 0; o < s.n_out; ++o) st->slots[s.out_base + o] = Packet::empty(st->ts);
        for (int d : s.direct_succ) st->ready_ns[d] = now_ns();
        orphans.push_back(st);
      }
    });
  }
  for (auto& st : orphans) std::get<0>(ports).try_put(st);
  // The flush frame: after the last frame of a stream that ended normally, not on stop or error.
  if (flush && s.next > 0 && !stop.load() && error_frame.load() == LLONG_MAX) {
    Timestamp ts{s.next, now_ns(), s.last_media_s};
    ts.end_of_stream = true;
    std::vector<Packet>& outs = s.scratch;
    outs.assign(s.n_out, Packet::empty(ts));
    {
      std::lock_guard lock(frames_mu);
      end_frame = s.next + 1;
    }
    if (Msg st = admit(s, ts, outs, ts.capture_ns)) {
      ++s.next;
      std::get<0>(ports).try_put(st);
    }
  }
}

void Scheduler::Impl::pump_body(RtNode& s, Credits c, Pump::output_ports_type& ports) {
  s.credits += c;
  while (!s.ended && s.credits > 0) {
    if (stop.load() || s.next >= end_frame) return end_source(s, ports);
    std::vector<Packet>& outs = s.scratch;  // reused: admit() moves the packets out
    outs.assign(s.n_out, Packet());
    Timestamp ts{s.next, now_ns(), 0.0};
    int64_t ready = 0;
    if (s.live) {
      std::lock_guard lock(s.live_mu);
      if (s.ring.empty()) {
        if (s.capture_ended) break;
        return;  // the capture thread sends 0 credits when the next frame arrives
      }
      LiveFrame f = std::move(s.ring.front());
      s.ring.pop_front();
      ts.capture_ns = f.ts.capture_ns;
      ts.media_time_s = f.ts.media_time_s;
      for (int o = 0; o < s.n_out; ++o) outs[o] = f.outputs[o].with_timestamp(ts);
      ready = now_ns();
    } else {
      ProcessContext ctx(*s.cfg->spec, ts, nullptr, outs.data());
      const int64_t t0 = ts.capture_ns;  // one clock read serves as capture and start time
      try {
        s.node->process(ctx);
      } catch (const std::exception& e) {
        on_error(s, ts.frame, e.what());
        return end_source(s, ports);
      }
      if (ctx.ended()) return end_source(s, ports);
      ts = ctx.timestamp();
      ready = now_ns();
      record(s, ts.frame, t0, ready, tbb::this_task_arena::current_thread_index());
      for (auto& p : outs) p = p.empty() ? Packet::empty(ts) : p.with_timestamp(ts);
    }
    Msg st = admit(s, ts, outs, ready);
    if (!st) return end_source(s, ports);
    --s.credits;
    ++s.next;
    s.last_media_s = ts.media_time_s;
    std::get<0>(ports).try_put(st);
  }
  if (s.live && !s.ended) {
    std::lock_guard lock(s.live_mu);
    if (!s.capture_ended || !s.ring.empty()) return;
  } else {
    return;
  }
  end_source(s, ports);
}

void Scheduler::Impl::capture_loop(RtNode& s) {
  int64_t seq = 0;
  while (!stop.load() && !s.ended.load()) {
    std::vector<Packet> outs(s.n_out);
    Timestamp ts{seq, now_ns(), 0.0};
    ProcessContext ctx(*s.cfg->spec, ts, nullptr, outs.data());
    const int64_t t0 = now_ns();
    try {
      s.node->process(ctx);
    } catch (const std::exception& e) {
      on_error(s, s.next, e.what());
      break;
    }
    if (ctx.ended()) break;
    record(s, seq, t0, now_ns(), 1000 + s.index);
    ts = ctx.timestamp();
    for (auto& p : outs) p = p.empty() ? Packet::empty(ts) : p.with_timestamp(ts);
    {
      std::lock_guard lock(s.live_mu);
      if (static_cast<int>(s.ring.size()) >= s.queue_capacity) {
        s.ring.pop_front();
        ++s.live_dropped;
      }
      s.ring.push_back({ts, std::move(outs)});
    }
    ++seq;
    s.pump->try_put(0);
  }
  {
    std::lock_guard lock(s.live_mu);
    s.capture_ended = true;
  }
  s.pump->try_put(0);
  g->release_wait();
}

void Scheduler::Impl::run_node(RtNode& n, const Msg& st) {
  const int64_t frame = st->ts.frame;
  const Packet* ins[kMaxPorts];
  for (size_t i = 0; i < n.input_slots.size(); ++i)
    ins[i] = n.input_slots[i] < 0 ? &kEmptyPacket : &st->slots[n.input_slots[i]];
  bool skip = frame >= error_frame.load(std::memory_order_relaxed) ||
              (st->ts.end_of_stream && !n.cfg->spec->runs_on_flush(ins));
  if (n.gated) {
    const int behind = n.waiting.fetch_sub(1, std::memory_order_relaxed) - 1;
    if (!skip && n.drop_capacity > 0 && behind >= n.drop_capacity) {
      skip = true;
      n.drops.fetch_add(1, std::memory_order_relaxed);
    }
  }
  if (!skip) {
    if (n.serial) {  // one frame at a time: plain stores, no locked instructions on the hot path
      n.calls.store(n.calls.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    } else if (const int slot = tbb::this_task_arena::current_thread_index();
               slot >= 0 && slot < n.n_slot_calls) {
      auto& c = n.slot_calls[slot].n;
      c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    } else {
      n.calls.fetch_add(1, std::memory_order_relaxed);
    }
  }
  const bool timed =
      !skip &&
      (tracer || static_cast<uint64_t>(frame) % n.stride.load(std::memory_order_relaxed) == 0);
  const int64_t t0 = timed ? now_ns() : 0;
  Packet* outs = &st->slots[n.out_base];
  Packet* owned[kMaxPorts];
  if (!n.owns.empty())
    for (size_t i = 0; i < n.owns.size(); ++i)
      owned[i] = n.owns[i] ? &st->slots[n.input_slots[i]] : nullptr;
  if (!skip) {
    ProcessContext ctx(*n.cfg->spec, st->ts, ins, outs, n.owns.empty() ? nullptr : owned);
    try {
      n.node->process(ctx);
    } catch (const std::exception& e) {
      on_error(n, frame, e.what());
    } catch (...) {
      on_error(n, frame, "unknown exception");
    }
  }
  const bool failed = frame >= error_frame.load(std::memory_order_relaxed);
  for (int o = 0; o < n.n_out; ++o) {
    if (failed || (outs[o].empty() && outs[o].frame() != frame))
      outs[o] = Packet::empty(st->ts);
    else if (outs[o].frame() != frame)
      outs[o] = outs[o].with_timestamp(st->ts);  // a held value
  }
  int64_t t1 = 0;  // 0: this call was not timed, so its successors do not time their wait
  if (timed) {
    t1 = now_ns();
    const int64_t ready = st->ready_ns[n.index];
    if (frame >= opts.warmup) {
      if (n.serial) {
        n.proc.add_exclusive(t1 - t0);
        if (ready) n.wait.add_exclusive(t0 - ready);
      } else {
        n.proc.add(t1 - t0);
        if (ready) n.wait.add(t0 - ready);
      }
    }
    if (tracer)
      tracer->record(tbb::this_task_arena::current_thread_index(), {n.index, frame, t0, t1});
    // Store only on a change: the node's line is read by every worker on every call.
    if (t1 - t0 >= kCheapNs) {
      if (n.cheap_streak.load(std::memory_order_relaxed) != 0)
        n.cheap_streak.store(0, std::memory_order_relaxed);
      if (n.stride.load(std::memory_order_relaxed) != 1)
        n.stride.store(1, std::memory_order_relaxed);
    } else if (const int streak = n.cheap_streak.load(std::memory_order_relaxed) + 1;
               streak >= kCheapStreak) {
      if (n.stride.load(std::memory_order_relaxed) != kSampleStride)
        n.stride.store(kSampleStride, std::memory_order_relaxed);
    } else {
      n.cheap_streak.store(streak, std::memory_order_relaxed);
    }
  }
  for (int d : n.direct_succ) st->ready_ns[d] = t1;
  if (n.sink && st->remaining.fetch_sub(1, std::memory_order_acq_rel) == 1) complete(*st);
}

void Scheduler::Impl::record(RtNode& n, int64_t frame, int64_t t0, int64_t t1, int track) {
  n.calls.fetch_add(1, std::memory_order_relaxed);
  if (frame >= opts.warmup) n.proc.add(t1 - t0);
  if (tracer) tracer->record(track, {n.index, frame, t0, t1});
}

void Scheduler::Impl::complete(FrameState& st) {
  const int64_t t = now_ns();
  if (st.ts.frame >= opts.warmup && !st.ts.end_of_stream) {
    latency.add(t - st.ts.capture_ns);
    measured.fetch_add(1, std::memory_order_relaxed);
  }
  int refill[kMaxSources];
  int n_refill = 0;
  Msg taken;  // released after the lock
  {
    std::lock_guard lock(frames_mu);
    for (int s : sources)
      if (st.admitted[s]) refill[n_refill++] = s;
    taken = frames.take(st.ts.frame);
    --live_frames;
    end_ns = t;
  }
  done.fetch_add(1, std::memory_order_relaxed);
  for (int i = 0; i < n_refill; ++i) nodes[refill[i]]->pump->try_put(1);
}

RunReport Scheduler::Impl::report() const {
  RunReport r;
  r.graph = graph.name;
  r.frames = measured.load();
  r.frames_total = done.load();
  r.threads = threads;
  r.seconds = (end_ns - start_ns) / 1e9;
  const double measured_s = (end_ns - (measure_start_ns ? measure_start_ns : start_ns)) / 1e9;
  r.fps = measured_s > 0 ? r.frames / measured_s : 0;
  r.latency_p50_us = latency.percentile(0.5) / 1e3;
  r.latency_p99_us = latency.percentile(0.99) / 1e3;
  r.peak_rss_mb = peak_rss_mb();
  r.max_frames_in_flight = max_seen_in_flight;
  for (const auto& n : nodes) {
    NodeReport nr;
    nr.id = n->cfg->id;
    nr.type = n->cfg->spec->name;
    nr.calls = n->calls.load();
    nr.timed_calls = n->proc.count();
    nr.drops = n->drops.load();
    nr.p50_us = n->proc.percentile(0.5) / 1e3;
    nr.p90_us = n->proc.percentile(0.9) / 1e3;
    nr.p99_us = n->proc.percentile(0.99) / 1e3;
    nr.max_us = n->proc.max() / 1e3;
    nr.queue_wait_p50_us = n->wait.percentile(0.5) / 1e3;
    if (n->source) {
      nr.drops = n->live_dropped;
      r.sources.push_back(
          {n->cfg->id, n->admitted, n->live_dropped, n->live ? "drop_oldest" : "block"});
    }
    r.nodes.push_back(nr);
  }
  r.error = error;
  r.interrupted = stop.load() && error.empty();
  return r;
}

Scheduler::Scheduler(const ValidGraph& graph, RunOptions options)
    : impl_(std::make_unique<Impl>(graph, std::move(options))) {
  impl_->build_runtime();
}

Scheduler::~Scheduler() {
  if (impl_->opened && !impl_->closed) close();
}

RunReport Scheduler::run() {
  Impl& m = *impl_;
  std::filesystem::create_directories(m.opts.out_dir);
  if (!m.opened) {
    for (auto& n : m.nodes) {
      try {
        n->node = n->cfg->spec->factory(ParamSet(n->cfg->spec, n->cfg->params));
        n->node->open(NodeEnv{n->cfg->id, m.opts.out_dir});
      } catch (const std::exception& e) {
        m.opened = true;  // close what was opened
        throw RuntimeError("node '" + n->cfg->id + "' (" + n->cfg->spec->name +
                           ") cannot open: " + e.what());
      }
    }
    m.opened = true;
  } else {
    for (auto& n : m.nodes) n->node->reset();
  }
  size_t credits = 3;  // 2 to spare, and the flush frame
  for (int s : m.sources) credits += m.nodes[s]->cfg->max_in_flight;
  m.frames.reset(2 * credits);
  m.live_frames = 0;
  for (auto& n :
       m.nodes) {  // early frames at a serial node are all alive: credits bound their span
    n->next_frame = 0;
    n->early.assign(std::bit_ceil(credits), Msg());
  }
  m.end_frame = m.opts.max_frames >= 0 ? m.opts.max_frames + m.opts.warmup : LLONG_MAX;
  m.stop = false;
  m.error_frame = LLONG_MAX;
  m.error.clear();
  m.tracer = m.opts.trace ? std::make_unique<Tracer>(true) : nullptr;
  for (auto& e : m.prev_edges) e->pending_frame = -1;
  for (auto& n : m.nodes) {
    n->next = 0;
    n->credits = 0;
    n->ended = false;
    n->capture_ended = false;
    n->ring.clear();
    if (n->source) {
      n->live = n->cfg->overflow_set ? n->cfg->overflow == Overflow::drop_oldest : n->node->live();
    }
  }
  const int wanted = m.opts.threads >= 0 ? m.opts.threads : m.graph.threads;
  m.threads = wanted > 0 ? wanted : tbb::info::default_concurrency();
  for (auto& n : m.nodes)
    if (!n->source && !n->serial) {
      n->n_slot_calls = m.threads;
      n->slot_calls = std::make_unique<SlotCounter[]>(static_cast<size_t>(m.threads));
    }
  tbb::task_arena arena(m.threads);
  m.start_ns = now_ns();
  m.end_ns = m.start_ns;
  arena.execute([&] {
    flow::graph fg;
    m.g = &fg;
    struct Unwire {  // also when wait_for_all rethrows: flow nodes must go before the graph
      Impl& m;
      ~Unwire() {
        m.unwire();
        m.g = nullptr;
      }
    } unwire{m};
    m.wire(fg);
    for (int s : m.sources) {
      RtNode& n = *m.nodes[s];
      if (n.live) {
        fg.reserve_wait();
        n.capture = std::thread([&m, &n] { m.capture_loop(n); });
      }
    }
    for (int s : m.sources) m.nodes[s]->pump->try_put(m.nodes[s]->max_in_flight);
    fg.wait_for_all();
    for (int s : m.sources)
      if (m.nodes[s]->capture.joinable()) m.nodes[s]->capture.join();
  });
  for (auto& n : m.nodes) {
    for (int i = 0; i < n->n_slot_calls; ++i) n->calls += n->slot_calls[i].n.load();
    n->n_slot_calls = 0;
    n->slot_calls.reset();
  }
  return m.report();
}

std::string Scheduler::close() {
  Impl& m = *impl_;
  m.closed = true;
  std::string errors;
  for (auto& n : m.nodes) {
    if (!n->node) continue;
    try {
      n->node->close();
    } catch (const std::exception& e) {
      errors += "node '" + n->cfg->id + "' (" + n->cfg->spec->name +
                ") failed to close: " + e.what() + "\n";
    }
  }
  return errors;
}

void Scheduler::request_stop() {
  impl_->stop.store(true);
}

Progress Scheduler::progress() const {
  Progress p;
  p.frames_done = impl_->done.load();
  p.seconds = (now_ns() - impl_->start_ns) / 1e9;
  int64_t expected = impl_->opts.max_frames >= 0 ? impl_->opts.max_frames + impl_->opts.warmup : -1;
  for (int s : impl_->sources) {
    const Node* node = impl_->nodes[s]->node.get();
    const int64_t e = node ? node->expected_frames() : -1;
    if (e >= 0) expected = expected < 0 ? e : std::min(expected, e);
  }
  p.frames_expected = expected;
  return p;
}

void Scheduler::write_trace(const std::filesystem::path& path) const {
  if (!impl_->tracer) throw RuntimeError("no trace was recorded (RunOptions::trace is off)");
  std::vector<std::string> names;
  for (const auto& n : impl_->nodes) names.push_back(n->cfg->id);
  impl_->tracer->write(path, names, impl_->start_ns);
}

Node* Scheduler::node(const std::string& id) {
  for (auto& n : impl_->nodes)
    if (n->cfg->id == id) return n->node.get();
  return nullptr;
}

}  // namespace hf
