// A bounds-checked reader for TFLite model files (FlatBuffer, schema "TFL3"), written by hand so
// the plugin needs neither TensorFlow nor the flatbuffers library.
//
// It reads the first subgraph of a model into plain structs: tensors, operators with the builtin
// options of the ops the MediaPipe hand models use, and constant data. float16 weights consumed
// by DEQUANTIZE ops are converted to float32 and those DEQUANTIZE ops are folded away, so the
// graph that remains is float32 end to end. Any malformed, truncated or hostile file throws
// std::runtime_error; no read ever leaves the file's bytes.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace handflow::mp {

// Values from the TFLite schema (enum TensorType).
enum class TensorType : int8_t {
  kFloat32 = 0,
  kFloat16 = 1,
  kInt32 = 2,
  kUint8 = 3,
  kInt64 = 4,
  kString = 5,
  kBool = 6,
  kInt16 = 7,
  kComplex64 = 8,
  kInt8 = 9,
};

// The builtin operator codes this project understands (enum BuiltinOperator); others are kept
// as their raw number and rejected by the XNNPACK builder.
namespace op {
inline constexpr int32_t kAdd = 0;
inline constexpr int32_t kAveragePool2d = 1;
inline constexpr int32_t kConcatenation = 2;
inline constexpr int32_t kConv2d = 3;
inline constexpr int32_t kDepthwiseConv2d = 4;
inline constexpr int32_t kDequantize = 6;
inline constexpr int32_t kFullyConnected = 9;
inline constexpr int32_t kLogistic = 14;
inline constexpr int32_t kMaxPool2d = 17;
inline constexpr int32_t kReshape = 22;
inline constexpr int32_t kResizeBilinear = 23;
inline constexpr int32_t kCustom = 32;
inline constexpr int32_t kPad = 34;
inline constexpr int32_t kMean = 40;
inline constexpr int32_t kPrelu = 54;
}  // namespace op

// Name of a builtin operator code for error messages ("op#123" for unknown ones).
std::string builtin_op_name(int32_t code);

enum class Padding : int8_t { kSame = 0, kValid = 1 };
enum class Activation : int8_t {
  kNone = 0,
  kRelu = 1,
  kReluN1To1 = 2,
  kRelu6 = 3,
  kTanh = 4,
  kSignBit = 5,
};

// The union of the builtin options of the supported ops; each op fills only its own fields and
// the rest keep the schema defaults.
struct OpOptions {
  Padding padding = Padding::kSame;
  int32_t stride_w = 1;
  int32_t stride_h = 1;
  int32_t dilation_w = 1;
  int32_t dilation_h = 1;
  int32_t filter_w = 1;  // pooling window
  int32_t filter_h = 1;
  int32_t depth_multiplier = 1;
  Activation activation = Activation::kNone;
  bool align_corners = false;       // RESIZE_BILINEAR
  bool half_pixel_centers = false;  // RESIZE_BILINEAR
  bool keep_dims = false;           // MEAN
  bool keep_num_dims = false;       // FULLY_CONNECTED
  int32_t axis = 0;                 // CONCATENATION
  std::vector<int32_t> new_shape;   // RESHAPE (optional in the file; the output shape rules)
};

struct Tensor {
  std::string name;
  std::vector<int32_t> shape;
  TensorType type = TensorType::kFloat32;
  uint32_t buffer = 0;  // index into the model's buffers; 0 = no data
};

struct Operator {
  int32_t code = 0;             // builtin operator code
  std::string custom_code;      // for CUSTOM ops, to name them in errors
  std::vector<int32_t> inputs;  // tensor indices, -1 = optional input left out
  std::vector<int32_t> outputs;
  OpOptions options;
};

class TfliteModel {
 public:
  // Reads and parses a file; throws std::runtime_error naming the file on any problem.
  static TfliteModel from_file(const std::string& path);
  // Parses bytes already in memory (tests use this for corrupted variants).
  static TfliteModel from_bytes(std::span<const uint8_t> bytes);

  const std::vector<Tensor>& tensors() const { return tensors_; }
  // Operators in execution order, without the DEQUANTIZE ops folded into constants.
  const std::vector<Operator>& operators() const { return operators_; }
  const std::vector<int32_t>& inputs() const { return inputs_; }
  const std::vector<int32_t>& outputs() const { return outputs_; }
  const std::string& subgraph_name() const { return subgraph_name_; }
  int folded_dequantize_ops() const { return folded_dequantize_; }

  // Whether tensor t holds constant data (a weight, a bias, a shape...).
  bool is_constant(int32_t t) const;
  // Constant float32 data of tensor t (converted from float16 when it was dequantized); empty
  // when the tensor has no float data. The storage lives as long as this model and has
  // kTailPadding spare bytes after the data, since XNNPACK may read a little past the end.
  std::span<const float> constant_floats(int32_t t) const;
  // Constant integer data of tensor t (int32 or int64 in the file); throws if there is none.
  std::vector<int64_t> constant_ints(int32_t t) const;
  // Product of the dimensions of tensor t.
  size_t num_elements(int32_t t) const;

  static constexpr size_t kTailPadding = 64;

 private:
  void check_tensor_index(int32_t t, const char* what) const;

  std::vector<Tensor> tensors_;
  std::vector<Operator> operators_;
  std::vector<int32_t> inputs_;
  std::vector<int32_t> outputs_;
  std::string subgraph_name_;
  // Raw bytes of each buffer (copied out of the file: the file's alignment is not guaranteed).
  std::vector<std::vector<uint8_t>> buffers_;
  // Per tensor: float32 constant data, empty if none. Vectors are sized with padding.
  std::vector<std::vector<float>> floats_;
  std::vector<size_t> float_counts_;
  int folded_dequantize_ = 0;

  friend class TfliteParser;
};

}  // namespace handflow::mp
