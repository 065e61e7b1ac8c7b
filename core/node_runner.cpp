#include "core/node_runner.hpp"

#include <unistd.h>
#include <atomic>

#include "core/graph_config.hpp"
#include "core/profiler.hpp"

namespace hf {

NodeRunner::NodeRunner(const std::string& yaml, const Registry& reg) {
  const NodeConfig c = parse_node_snippet(yaml, "NodeRunner");
  spec_ = &reg.get(c.type);
  id_ = c.id;
  node_ = spec_->factory(ParamSet(spec_, check_params(*spec_, c)));
  static std::atomic<int> counter{0};
  out_dir_ = std::filesystem::temp_directory_path() /
             ("handflow-noderunner-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  inputs_.resize(spec_->inputs.size());
  outputs_.resize(spec_->outputs.size());
}

NodeRunner::~NodeRunner() {
  if (opened_ && !closed_) {
    try {
      node_->close();
    } catch (...) {
    }
  }
}

Timestamp NodeRunner::next_ts() const {
  return Timestamp{frame_, now_ns(), media_time_ >= 0 ? media_time_ : frame_ / 30.0};
}

void NodeRunner::set(const std::string& port, Packet p) {
  const int i = spec_->input_index(port);
  if (i < 0)
    throw ConfigError("NodeRunner: node type '" + spec_->name + "' has no input '" + port + "'");
  inputs_[i] = p.with_timestamp(next_ts());
}

void NodeRunner::open_once() {
  if (opened_) return;
  std::filesystem::create_directories(out_dir_);
  node_->open(NodeEnv{id_, out_dir_});
  opened_ = true;
}

bool NodeRunner::step() {
  open_once();
  const Timestamp ts = next_ts();
  last_media_time_ = ts.media_time_s;
  std::vector<const Packet*> ins(inputs_.size());
  for (size_t i = 0; i < inputs_.size(); ++i) {
    if (inputs_[i].frame() != ts.frame) inputs_[i] = Packet::empty(ts);
    ins[i] = &inputs_[i];
  }
  // The runner holds the inputs for this step only, so the node may take those its spec says it
  // takes (a value the test still holds elsewhere is shared, and then copied).
  std::vector<Packet*> owned(inputs_.size());
  for (size_t i = 0; i < inputs_.size(); ++i)
    owned[i] = spec_->inputs[i].takes ? &inputs_[i] : nullptr;
  for (auto& o : outputs_) o = Packet();
  ProcessContext ctx(*spec_, ts, ins.data(), outputs_.data(), owned.data());
  ctx.set_corrupt_inputs(&corrupt_);
  node_->process(ctx);
  if (ctx.ended()) return false;
  for (auto& o : outputs_)
    if (o.empty()) o = Packet::empty(ctx.timestamp());
  ++frame_;
  media_time_ = -1;
  return true;
}

void NodeRunner::step_flush() {
  open_once();
  // The scheduler's flush frame carries the last frame's media time (unless one was set).
  Timestamp ts = next_ts();
  if (media_time_ < 0) ts.media_time_s = last_media_time_;
  ts.end_of_stream = true;
  std::vector<const Packet*> ins(inputs_.size());
  for (size_t i = 0; i < inputs_.size(); ++i) {
    inputs_[i] = Packet::empty(ts);
    ins[i] = &inputs_[i];
  }
  for (auto& o : outputs_) o = Packet();
  // As in the scheduler, a node with nothing to work on is not called on the flush frame.
  if (spec_->runs_on_flush(ins.data())) {
    ProcessContext ctx(*spec_, ts, ins.data(), outputs_.data());
    ctx.set_corrupt_inputs(&corrupt_);
    node_->process(ctx);
  }
  for (auto& o : outputs_)
    if (o.empty()) o = Packet::empty(ts);
  ++frame_;
  media_time_ = -1;
}

const Packet& NodeRunner::output(const std::string& port) const {
  const int i = spec_->output_index(port);
  if (i < 0)
    throw ConfigError("NodeRunner: node type '" + spec_->name + "' has no output '" + port + "'");
  return outputs_[i];
}

void NodeRunner::reset() {
  node_->reset();
  frame_ = 0;
}

void NodeRunner::close() {
  if (opened_ && !closed_) node_->close();
  closed_ = true;
}

}  // namespace hf
