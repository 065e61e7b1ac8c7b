// The scheduler's runtime nodes and the tbb::flow graph they are wired into (core/README.md,
// "Packet flow"): building them from the validated graph, which inputs a node may take, fusing
// parallel chains, the edges, and taking them down again.
#include "core/scheduler_impl.hpp"

namespace hf {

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

}  // namespace hf
