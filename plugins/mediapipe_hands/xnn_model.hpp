// Runs a parsed TFLite model (float32, after DEQUANTIZE folding) on XNNPACK.
//
// The model's operators are translated one to one into an XNNPACK subgraph; a runtime is created
// once with a pthreadpool of the requested size and fixed input/output buffers owned here, so
// invoke() allocates nothing. CONCATENATION, which this XNNPACK snapshot lacks, runs on the host
// after the XNNPACK runtime: its inputs become extra runtime outputs (the palm detector only
// concatenates its final heads). Unsupported ops or parameters throw std::runtime_error at
// construction, naming the operator. An XnnModel serves one thread at a time (invoke() writes
// its buffers); concurrent users need one each.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "plugins/mediapipe_hands/tflite_model.hpp"

struct xnn_runtime;
struct pthreadpool;

namespace handflow::mp {

class XnnModel {
 public:
  // num_threads = 1 runs on the calling thread; N > 1 uses a private pool of N threads.
  XnnModel(TfliteModel model, int num_threads);
  ~XnnModel();
  XnnModel(const XnnModel&) = delete;
  XnnModel& operator=(const XnnModel&) = delete;

  // Convenience: parse a file and build it.
  static std::unique_ptr<XnnModel> from_file(const std::string& path, int num_threads);

  size_t num_inputs() const { return inputs_.size(); }
  size_t num_outputs() const { return outputs_.size(); }
  const std::vector<int32_t>& input_shape(size_t i = 0) const;
  const std::vector<int32_t>& output_shape(size_t i) const;

  // Copies input_size(i) floats from data into input i (NHWC, as in the TFLite file).
  void set_input(const float* data) { set_input(0, data); }
  void set_input(size_t i, const float* data);
  // The input buffer itself, for writing the preprocessed image in place without a copy.
  std::span<float> input(size_t i = 0);

  void invoke();

  // Output i of the TFLite model, valid until the next invoke().
  std::span<const float> output(size_t i) const;

  int num_threads() const { return num_threads_; }
  const TfliteModel& model() const { return model_; }

 private:
  // Owned float storage with XNNPACK's read-past-the-end slack.
  struct Buffer {
    int32_t tensor = -1;
    size_t size = 0;  // in floats
    std::vector<float> data;
  };
  // A CONCATENATION done on the host, from external XNNPACK outputs (or earlier host results).
  struct HostConcat {
    std::vector<int32_t> inputs;
    int32_t output = -1;
    size_t outer = 1;                 // product of dimensions before the axis
    std::vector<size_t> inner_sizes;  // per input: its slice size (axis dim x later dims)
    std::vector<const float*> sources;
    float* destination = nullptr;
  };

  void build();
  float* buffer_for(int32_t tensor);
  const float* buffer_for(int32_t tensor) const;

  TfliteModel model_;
  int num_threads_ = 1;
  pthreadpool* pool_ = nullptr;
  xnn_runtime* runtime_ = nullptr;
  std::vector<Buffer> inputs_;
  std::vector<Buffer> outputs_;    // the model's outputs, in model order
  std::vector<Buffer> host_only_;  // XNNPACK outputs that only feed host concatenations
  std::vector<HostConcat> concats_;
  std::vector<std::vector<float>> scratch_;  // zero biases and reshaped constants we create
};

}  // namespace handflow::mp
