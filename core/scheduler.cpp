// Running a node on a frame, completing frames, and the run itself: opening, running and
// closing the nodes, stop requests, progress and the report. The pieces: core/scheduler_impl.hpp.
#include "core/log.hpp"
#include "core/scheduler_impl.hpp"

namespace hf {
namespace sched {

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

}  // namespace sched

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
    ctx.set_corrupt_inputs(n.corrupt.get());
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
  r.nodes.reserve(nodes.size());
  for (const auto& n : nodes) {
    NodeReport& nr = r.nodes.emplace_back();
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
    nr.histogram = n->proc.bins();
    if (n->corrupt) {
      nr.corrupt_inputs = n->corrupt->count();
      nr.corrupt_examples = n->corrupt->examples();
    }
    if (n->source) {
      nr.drops = n->live_dropped;
      r.sources.push_back(
          {n->cfg->id, n->admitted, n->live_dropped, n->live ? "drop_oldest" : "block"});
    }
  }
  r.error = error;
  r.error_node = error_node;
  if (!error_node.empty()) r.error_frame = error_frame.load();
  r.interrupted = stop.load() && error.empty();
  return r;
}

int default_max_in_flight(int threads, bool live) {
  return live ? 4 : std::max(4, 4 * threads);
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
        log().debug("node '{}' ({}) opened", n->cfg->id, n->cfg->spec->name);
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
  const int wanted = m.opts.threads >= 0 ? m.opts.threads : m.graph.threads;
  m.threads = wanted > 0 ? wanted : tbb::info::default_concurrency();
  for (int s : m.sources) {
    RtNode& n = *m.nodes[s];
    n.live = n.cfg->overflow_set ? n.cfg->overflow == Overflow::drop_oldest : n.node->live();
    n.max_in_flight =
        n.cfg->max_in_flight ? n.cfg->max_in_flight : default_max_in_flight(m.threads, n.live);
  }
  size_t credits = 3;  // 2 to spare, and the flush frame
  for (int s : m.sources) credits += m.nodes[s]->max_in_flight;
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
  m.error_node.clear();
  m.tracer = m.opts.trace ? std::make_unique<Tracer>(true) : nullptr;
  for (auto& e : m.prev_edges) e->pending_frame = -1;
  for (auto& n : m.nodes) {
    n->corrupt = std::make_unique<CorruptInputs>(m.opts.strict);
    n->next = 0;
    n->credits = 0;
    n->ended = false;
    n->capture_ended = false;
    n->ring.clear();
  }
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
      log().debug("node '{}' ({}) closed", n->cfg->id, n->cfg->spec->name);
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
  std::vector<Tracer::NodeName> names;
  for (const auto& n : impl_->nodes) names.push_back({n->cfg->id, n->cfg->spec->name});
  impl_->tracer->write(path, impl_->graph.name, names, impl_->start_ns);
}

Node* Scheduler::node(const std::string& id) {
  for (auto& n : impl_->nodes)
    if (n->cfg->id == id) return n->node.get();
  return nullptr;
}

}  // namespace hf
