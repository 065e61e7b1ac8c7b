// NodeRunner: runs one node outside a graph, frame by frame, through the same
// construct -> open -> process -> close / reset path the scheduler uses. Every node test uses it.
//
//   hf::NodeRunner r("type: identity\nparams: { work_us: 0 }");
//   r.set("in", cv::Mat(4, 4, CV_8UC1));
//   r.step();
//   const cv::Mat& out = r.output("out").get<cv::Mat>();
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/node.hpp"
#include "core/registry.hpp"

namespace hf {

class NodeRunner {
 public:
  // `yaml`: one node entry: `type:` and optional `params:` (and `id:`). Throws ConfigError.
  explicit NodeRunner(const std::string& yaml, const Registry& reg = Registry::global());
  ~NodeRunner();
  NodeRunner(const NodeRunner&) = delete;
  NodeRunner& operator=(const NodeRunner&) = delete;

  // Where output files go (default: a fresh folder under the system temp dir). Before the first
  // step.
  void set_out_dir(const std::filesystem::path& dir) { out_dir_ = dir; }
  const std::filesystem::path& out_dir() const { return out_dir_; }

  // Inputs of the next frame; inputs not set are empty.
  void set(const std::string& port, Packet p);
  template <class T>
  void set(const std::string& port, T value) {
    set(port, Packet::make(std::move(value), next_ts()));
  }
  // Media time of the next frame (default: frame / 30).
  void set_media_time(double s) { media_time_ = s; }

  // Runs process() for one frame (opening the node first if needed). Returns false when a
  // source ended its stream. Exceptions from the node propagate.
  bool step();
  // Runs the flush frame (Timestamp::end_of_stream, every input empty) as the scheduler does
  // after the last frame: process() is called only for a node whose spec asks for it.
  void step_flush();
  const Packet& output(const std::string& port) const;
  template <class T>
  const T* get(const std::string& port) const {
    return output(port).get_if<T>();
  }
  int64_t frame() const { return frame_; }  // frames stepped so far

  void reset();  // node reset(); frame numbering starts again at 0
  void close();
  Node& node() { return *node_; }
  // The corrupt inputs the node reported (ProcessContext::corrupt_input), counted as in a run.
  const CorruptInputs& corrupt_inputs() const { return corrupt_; }
  const NodeSpec& spec() const { return *spec_; }

 private:
  Timestamp next_ts() const;
  void open_once();

  const NodeSpec* spec_;
  std::string id_;
  std::unique_ptr<Node> node_;
  std::filesystem::path out_dir_;
  bool opened_ = false, closed_ = false;
  int64_t frame_ = 0;
  double media_time_ = -1, last_media_time_ = 0;
  std::vector<Packet> inputs_, outputs_;
  CorruptInputs corrupt_;
};

}  // namespace hf
