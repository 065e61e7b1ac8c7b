// The scheduler's sources (core/README.md, "Backpressure"): admitting a frame against the
// source's credits, the serial pump of an ordinary source, the capture thread and ring of a live
// one, and the end of a stream (with the flush frame).
#include "core/scheduler_impl.hpp"

namespace hf {

void Scheduler::Impl::on_error(const RtNode& n, int64_t frame, const std::string& what) {
  {
    std::lock_guard lock(error_mu);
    if (frame < error_frame.load()) {
      error_frame.store(frame);
      error_node = n.cfg->id;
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
  s.admitted += !ts.end_of_stream;  // the flush frame is no captured frame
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
      ctx.set_stop_flag(&stop);
      ctx.set_corrupt_inputs(s.corrupt.get());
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
    ctx.set_stop_flag(&stop);
    ctx.set_corrupt_inputs(s.corrupt.get());
    const int64_t t0 = now_ns();
    try {
      s.node->process(ctx);
    } catch (const std::exception& e) {
      on_error(s, s.next, e.what());
      break;
    }
    if (ctx.ended()) break;
    const int64_t t1 = now_ns();
    record(s, seq, t0, t1, 1000 + s.index);
    ts = ctx.timestamp();
    // Captured when process() returned with the frame: it mostly waits for the camera, and
    // that wait is not the frame's latency.
    ts.capture_ns = t1;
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

}  // namespace hf
