// TFLite FlatBuffer reader: see tflite_model.hpp. Field numbers follow tensorflow/lite/schema/
// schema.fbs; a FlatBuffer table starts with a signed offset to its vtable, whose uint16 entries
// give each field's offset inside the table (0 = absent, i.e. the schema default).
#include "plugins/mediapipe_hands/tflite_model.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

namespace handflow::mp {

static_assert(std::endian::native == std::endian::little, "TFLite files are little-endian");

namespace {

[[noreturn]] void fail(const std::string& message) {
  throw std::runtime_error("TFLite model: " + message);
}

// Limits that no sane model reaches; they bound the work a hostile file can cause.
constexpr size_t kMaxRank = 8;
constexpr size_t kMaxOpArity = 64;
constexpr size_t kMaxNameBytes = 4096;
constexpr uint64_t kMaxTensorElements = uint64_t{1} << 31;

// FlatBuffers field ids (schema.fbs declaration order; a union takes two ids: type, value).
namespace model_f {
enum { kVersion = 0, kOperatorCodes = 1, kSubgraphs = 2, kBuffers = 4 };
}
namespace opcode_f {
enum { kDeprecatedCode = 0, kCustomCode = 1, kBuiltinCode = 3 };
}
namespace subgraph_f {
enum { kTensors = 0, kInputs = 1, kOutputs = 2, kOperators = 3, kName = 4 };
}
namespace tensor_f {
enum { kShape = 0, kType = 1, kBuffer = 2, kName = 3 };
}
namespace operator_f {
enum { kOpcodeIndex = 0, kInputs = 1, kOutputs = 2, kOptionsType = 3, kOptions = 4 };
}
namespace buffer_f {
enum { kData = 0, kOffset = 1, kSize = 2 };
}

// BuiltinOptions union members we parse.
enum OptionsType : uint8_t {
  kNoOptions = 0,
  kConv2dOptions = 1,
  kDepthwiseConv2dOptions = 2,
  kPool2dOptions = 5,
  kFullyConnectedOptions = 8,
  kConcatenationOptions = 10,
  kAddOptions = 11,
  kResizeBilinearOptions = 15,
  kReshapeOptions = 17,
  kPadOptions = 22,
  kReducerOptions = 27,
};

// The operators we know: name for messages and the options table they carry.
struct OpInfo {
  int32_t code;
  const char* name;
  uint8_t options;
};
constexpr OpInfo kKnownOps[] = {
    {op::kAdd, "ADD", kAddOptions},
    {op::kAveragePool2d, "AVERAGE_POOL_2D", kPool2dOptions},
    {op::kConcatenation, "CONCATENATION", kConcatenationOptions},
    {op::kConv2d, "CONV_2D", kConv2dOptions},
    {op::kDepthwiseConv2d, "DEPTHWISE_CONV_2D", kDepthwiseConv2dOptions},
    {op::kDequantize, "DEQUANTIZE", kNoOptions},
    {op::kFullyConnected, "FULLY_CONNECTED", kFullyConnectedOptions},
    {op::kLogistic, "LOGISTIC", kNoOptions},
    {op::kMaxPool2d, "MAX_POOL_2D", kPool2dOptions},
    {op::kReshape, "RESHAPE", kReshapeOptions},
    {op::kResizeBilinear, "RESIZE_BILINEAR", kResizeBilinearOptions},
    {op::kCustom, "CUSTOM", kNoOptions},
    {op::kPad, "PAD", kPadOptions},
    {op::kMean, "MEAN", kReducerOptions},
    {op::kPrelu, "PRELU", kNoOptions},
};

const OpInfo* find_op(int32_t code) {
  for (const OpInfo& info : kKnownOps) {
    if (info.code == code) return &info;
  }
  return nullptr;
}

uint8_t expected_options(int32_t code) {
  const OpInfo* info = find_op(code);
  return info ? info->options : uint8_t{kNoOptions};
}

size_t element_size(TensorType type) {
  // Indexed by TensorType; 0 = not checked (strings, newer types).
  constexpr size_t kSizes[] = {4, 2, 4, 1, 8, 0, 1, 2, 8, 1};
  const auto i = static_cast<size_t>(static_cast<uint8_t>(type));
  return i < std::size(kSizes) ? kSizes[i] : 0;
}

float half_to_float(uint16_t h) {
  const uint32_t sign = uint32_t{h & 0x8000u} << 16;
  const uint32_t exponent = (h >> 10) & 0x1f;
  const uint32_t mantissa = h & 0x3ff;
  if (exponent == 0) {  // zero or subnormal: mantissa * 2^-24
    const float magnitude = std::ldexp(static_cast<float>(mantissa), -24);
    return sign ? -magnitude : magnitude;
  }
  const uint32_t bits = exponent == 0x1f ? sign | 0x7f800000u | (mantissa << 13)
                                         : sign | ((exponent + 112) << 23) | (mantissa << 13);
  return std::bit_cast<float>(bits);
}

struct Table {
  size_t pos = 0;  // start of the table object
  size_t vtable = 0;
  uint16_t vtable_size = 0;
  uint16_t object_size = 0;
};

struct Vector {
  size_t data = 0;  // first element
  uint32_t length = 0;
};

}  // namespace

// Walks the FlatBuffer; every access goes through need(), which checks it against the file size.
class TfliteParser {
 public:
  explicit TfliteParser(std::span<const uint8_t> bytes)
      : bytes_(bytes), budget_(4 * bytes.size() + (1u << 20)) {}

  TfliteModel parse();

 private:
  void need(size_t pos, size_t length, const char* what) const {
    if (pos > bytes_.size() || length > bytes_.size() - pos) {
      fail(std::string(what) + " at byte " + std::to_string(pos) + " (+" + std::to_string(length) +
           ") lies outside the " + std::to_string(bytes_.size()) +
           "-byte file (truncated or corrupted)");
    }
  }
  template <typename T>
  T read(size_t pos, const char* what) const {
    need(pos, sizeof(T), what);
    T value;
    std::memcpy(&value, bytes_.data() + pos, sizeof(T));
    return value;
  }
  // Charges bytes about to be copied or allocated: vectors shared by many tables could otherwise
  // make a small file expand into a huge model. A real model needs about 3x its size (copied
  // buffers plus float16 weights widened to float32).
  void spend(size_t n) {
    if (n > budget_) fail("model data is much larger than the file (overlapping vectors?)");
    budget_ -= n;
  }

  Table table_at(size_t pos, const char* what) const;
  size_t field(const Table& t, int id, size_t size, const char* what) const;
  template <typename T>
  T scalar(const Table& t, int id, T fallback, const char* what) const {
    const size_t pos = field(t, id, sizeof(T), what);
    return pos ? read<T>(pos, what) : fallback;
  }
  size_t follow(size_t pos, const char* what) const;  // a uoffset_t to its target
  bool has_table(const Table& t, int id) const { return field(t, id, 4, "table") != 0; }
  Table sub_table(const Table& t, int id, const char* what) const {
    return table_at(follow(field(t, id, 4, what), what), what);
  }
  Vector vector(const Table& t, int id, size_t element_size, const char* what) const;
  Table table_in(const Vector& v, uint32_t i, const char* what) const {
    return table_at(follow(v.data + size_t{i} * 4, what), what);
  }
  template <typename T>
  std::vector<T> scalars(const Table& t, int id, size_t max_length, const char* what);
  std::string string(const Table& t, int id, const char* what);

  void parse_operator(const Table& t, size_t num_codes, Operator& op);
  void parse_options(const Table& t, uint8_t type, OpOptions& o, const std::string& where);

  std::span<const uint8_t> bytes_;
  size_t budget_;
  std::vector<int32_t> codes_;
  std::vector<std::string> custom_codes_;
};

Table TfliteParser::table_at(size_t pos, const char* what) const {
  Table t;
  t.pos = pos;
  const int64_t vtable = static_cast<int64_t>(pos) - read<int32_t>(pos, what);
  if (vtable < 0 || static_cast<uint64_t>(vtable) >= bytes_.size()) {
    fail(std::string(what) + " at byte " + std::to_string(pos) + " has a vtable outside the file");
  }
  t.vtable = static_cast<size_t>(vtable);
  t.vtable_size = read<uint16_t>(t.vtable, what);
  t.object_size = read<uint16_t>(t.vtable + 2, what);
  if (t.vtable_size < 4 || t.vtable_size % 2 != 0 || t.object_size < 4) {
    fail(std::string(what) + " at byte " + std::to_string(pos) + " has a malformed vtable");
  }
  need(t.vtable, t.vtable_size, what);
  need(t.pos, t.object_size, what);
  return t;
}

size_t TfliteParser::field(const Table& t, int id, size_t size, const char* what) const {
  const size_t slot = 4 + 2 * static_cast<size_t>(id);
  if (slot + 2 > t.vtable_size) return 0;
  const uint16_t offset = read<uint16_t>(t.vtable + slot, what);
  if (offset == 0) return 0;
  if (offset < 4 || offset + size > t.object_size) {
    fail(std::string(what) + ": field " + std::to_string(id) + " lies outside its table");
  }
  return t.pos + offset;
}

size_t TfliteParser::follow(size_t pos, const char* what) const {
  const uint32_t offset = read<uint32_t>(pos, what);
  if (offset == 0) fail(std::string(what) + ": null offset at byte " + std::to_string(pos));
  const size_t target = pos + offset;
  need(target, 4, what);
  return target;
}

Vector TfliteParser::vector(const Table& t, int id, size_t element_size, const char* what) const {
  Vector v;
  const size_t pos = field(t, id, 4, what);
  if (!pos) return v;
  const size_t start = follow(pos, what);
  v.length = read<uint32_t>(start, what);
  v.data = start + 4;
  need(v.data, size_t{v.length} * element_size, what);  // length < 2^32, no overflow on 64-bit
  return v;
}

template <typename T>
std::vector<T> TfliteParser::scalars(const Table& t, int id, size_t max_length, const char* what) {
  const Vector v = vector(t, id, sizeof(T), what);
  if (v.length > max_length) {
    fail(std::string(what) + ": " + std::to_string(v.length) + " entries, at most " +
         std::to_string(max_length) + " expected");
  }
  spend(size_t{v.length} * sizeof(T));
  std::vector<T> out(v.length);
  if (v.length) std::memcpy(out.data(), bytes_.data() + v.data, size_t{v.length} * sizeof(T));
  return out;
}

std::string TfliteParser::string(const Table& t, int id, const char* what) {
  const Vector v = vector(t, id, 1, what);
  const size_t length = std::min<size_t>(v.length, kMaxNameBytes);  // names are for messages only
  spend(length);
  return std::string(reinterpret_cast<const char*>(bytes_.data() + v.data), length);
}

void TfliteParser::parse_options(const Table& t, uint8_t type, OpOptions& o,
                                 const std::string& where) {
  const char* what = "operator options";
  auto padding = [&](int id) {
    const auto p = scalar<int8_t>(t, id, 0, what);
    if (p != 0 && p != 1) fail(where + ": invalid padding " + std::to_string(p));
    return static_cast<Padding>(p);
  };
  auto activation = [&](int id) {
    const auto a = scalar<int8_t>(t, id, 0, what);
    if (a < 0 || a > 5) fail(where + ": invalid fused activation " + std::to_string(a));
    return static_cast<Activation>(a);
  };
  // Schema defaults are 0 for strides, filter sizes and depth multiplier; 1 for dilations.
  switch (type) {
    case kConv2dOptions:
      o.padding = padding(0);
      o.stride_w = scalar<int32_t>(t, 1, 0, what);
      o.stride_h = scalar<int32_t>(t, 2, 0, what);
      o.activation = activation(3);
      o.dilation_w = scalar<int32_t>(t, 4, 1, what);
      o.dilation_h = scalar<int32_t>(t, 5, 1, what);
      break;
    case kDepthwiseConv2dOptions:
      o.padding = padding(0);
      o.stride_w = scalar<int32_t>(t, 1, 0, what);
      o.stride_h = scalar<int32_t>(t, 2, 0, what);
      o.depth_multiplier = scalar<int32_t>(t, 3, 0, what);
      o.activation = activation(4);
      o.dilation_w = scalar<int32_t>(t, 5, 1, what);
      o.dilation_h = scalar<int32_t>(t, 6, 1, what);
      break;
    case kPool2dOptions:
      o.padding = padding(0);
      o.stride_w = scalar<int32_t>(t, 1, 0, what);
      o.stride_h = scalar<int32_t>(t, 2, 0, what);
      o.filter_w = scalar<int32_t>(t, 3, 0, what);
      o.filter_h = scalar<int32_t>(t, 4, 0, what);
      o.activation = activation(5);
      break;
    case kFullyConnectedOptions:
      o.activation = activation(0);
      if (scalar<int8_t>(t, 1, 0, what) != 0) fail(where + ": shuffled weights are unsupported");
      o.keep_num_dims = scalar<uint8_t>(t, 2, 0, what) != 0;
      break;
    case kConcatenationOptions:
      o.axis = scalar<int32_t>(t, 0, 0, what);
      o.activation = activation(1);
      break;
    case kAddOptions:
      o.activation = activation(0);
      break;
    case kResizeBilinearOptions:
      o.align_corners = scalar<uint8_t>(t, 2, 0, what) != 0;
      o.half_pixel_centers = scalar<uint8_t>(t, 3, 0, what) != 0;
      break;
    case kReshapeOptions:
      o.new_shape = scalars<int32_t>(t, 0, kMaxRank, "RESHAPE new_shape");
      break;
    case kReducerOptions:
      o.keep_dims = scalar<uint8_t>(t, 0, 0, what) != 0;
      break;
    default:
      break;  // PadOptions and others carry nothing we use
  }
  const bool windowed =
      type == kConv2dOptions || type == kDepthwiseConv2dOptions || type == kPool2dOptions;
  if (windowed && (o.stride_w < 1 || o.stride_h < 1 || o.dilation_w < 1 || o.dilation_h < 1)) {
    fail(where + ": strides and dilations must be >= 1");
  }
  if (type == kPool2dOptions && (o.filter_w < 1 || o.filter_h < 1)) {
    fail(where + ": pooling filter size must be >= 1");
  }
}

void TfliteParser::parse_operator(const Table& t, size_t num_codes, Operator& op) {
  const uint32_t index = scalar<uint32_t>(t, operator_f::kOpcodeIndex, 0, "operator");
  if (index >= num_codes) {
    fail("operator refers to opcode " + std::to_string(index) + " of " + std::to_string(num_codes));
  }
  op.code = codes_[index];
  op.custom_code = custom_codes_[index];
  op.inputs = scalars<int32_t>(t, operator_f::kInputs, kMaxOpArity, "operator inputs");
  op.outputs = scalars<int32_t>(t, operator_f::kOutputs, kMaxOpArity, "operator outputs");
  const std::string where = "operator " + builtin_op_name(op.code);
  const uint8_t type = scalar<uint8_t>(t, operator_f::kOptionsType, 0, "operator");
  const uint8_t expected = expected_options(op.code);
  if (type != kNoOptions && expected != kNoOptions && type != expected) {
    fail(where + ": builtin options of type " + std::to_string(type) + ", expected " +
         std::to_string(expected));
  }
  // Parse by the expected type so that absent options still yield the schema defaults.
  if (type != kNoOptions && has_table(t, operator_f::kOptions)) {
    parse_options(sub_table(t, operator_f::kOptions, "operator options"), expected, op.options,
                  where);
  } else if (expected == kConv2dOptions || expected == kDepthwiseConv2dOptions ||
             expected == kPool2dOptions) {
    fail(where + ": builtin options are missing");
  }
}

TfliteModel TfliteParser::parse() {
  if (bytes_.empty()) fail("the file is empty");
  if (bytes_.size() < 8)
    fail("the file is too small (" + std::to_string(bytes_.size()) + " bytes)");
  if (std::memcmp(bytes_.data() + 4, "TFL3", 4) != 0) {
    fail("not a TFLite file (no 'TFL3' identifier at byte 4)");
  }
  const Table root = table_at(read<uint32_t>(0, "root offset"), "model");
  const uint32_t version = scalar<uint32_t>(root, model_f::kVersion, 0, "model");
  if (version != 3) fail("schema version " + std::to_string(version) + ", expected 3");

  const Vector codes = vector(root, model_f::kOperatorCodes, 4, "operator codes");
  for (uint32_t i = 0; i < codes.length; ++i) {
    const Table c = table_in(codes, i, "operator code");
    const auto deprecated = scalar<int8_t>(c, opcode_f::kDeprecatedCode, 0, "operator code");
    const auto builtin = scalar<int32_t>(c, opcode_f::kBuiltinCode, 0, "operator code");
    // Old files only fill the int8 field, new ones both (deprecated one saturated at 127).
    codes_.push_back(std::max<int32_t>(deprecated, builtin));
    custom_codes_.push_back(string(c, opcode_f::kCustomCode, "custom code"));
  }

  TfliteModel model;
  const Vector buffers = vector(root, model_f::kBuffers, 4, "buffers");
  spend(size_t{buffers.length} * sizeof(std::vector<uint8_t>));
  model.buffers_.resize(buffers.length);
  for (uint32_t i = 0; i < buffers.length; ++i) {
    const Table b = table_in(buffers, i, "buffer");
    const Vector data = vector(b, buffer_f::kData, 1, "buffer data");
    size_t start = data.data, length = data.length;
    const uint64_t offset = scalar<uint64_t>(b, buffer_f::kOffset, 0, "buffer");
    if (length == 0 && offset > 1) {  // large models keep data after the FlatBuffer
      const uint64_t size = scalar<uint64_t>(b, buffer_f::kSize, 0, "buffer");
      if (offset > bytes_.size() || size > bytes_.size() - offset) {
        fail("buffer " + std::to_string(i) + " points outside the file");
      }
      start = static_cast<size_t>(offset);
      length = static_cast<size_t>(size);
    }
    spend(length);
    model.buffers_[i].assign(bytes_.begin() + start, bytes_.begin() + start + length);
  }

  const Vector subgraphs = vector(root, model_f::kSubgraphs, 4, "subgraphs");
  if (subgraphs.length == 0) fail("the model has no subgraph");
  const Table g = table_in(subgraphs, 0, "subgraph");
  model.subgraph_name_ = string(g, subgraph_f::kName, "subgraph name");

  const Vector tensors = vector(g, subgraph_f::kTensors, 4, "tensors");
  spend(size_t{tensors.length} * (sizeof(Tensor) + 2 * sizeof(std::vector<float>)));
  model.tensors_.resize(tensors.length);
  for (uint32_t i = 0; i < tensors.length; ++i) {
    const Table t = table_in(tensors, i, "tensor");
    Tensor& tensor = model.tensors_[i];
    tensor.shape = scalars<int32_t>(t, tensor_f::kShape, kMaxRank, "tensor shape");
    tensor.type = static_cast<TensorType>(scalar<int8_t>(t, tensor_f::kType, 0, "tensor"));
    tensor.buffer = scalar<uint32_t>(t, tensor_f::kBuffer, 0, "tensor");
    tensor.name = string(t, tensor_f::kName, "tensor name");
    const std::string where = "tensor " + std::to_string(i) + " '" + tensor.name + "'";
    if (tensor.buffer >= model.buffers_.size()) fail(where + ": buffer index out of range");
    uint64_t elements = 1;
    for (int32_t d : tensor.shape) {
      if (d < 0) fail(where + ": negative dimension");
      elements *= static_cast<uint64_t>(d);
      if (elements > kMaxTensorElements) fail(where + ": too many elements");
    }
    const size_t bytes = model.buffers_[tensor.buffer].size();
    const size_t element = element_size(tensor.type);
    if (bytes != 0 && element != 0 && bytes != elements * element) {
      fail(where + ": buffer has " + std::to_string(bytes) + " bytes, its shape needs " +
           std::to_string(elements * element));
    }
  }

  auto check_list = [&](const std::vector<int32_t>& list, bool allow_absent, const char* what) {
    for (int32_t t : list) {
      if ((t < 0 && !(allow_absent && t == -1)) || t >= static_cast<int32_t>(tensors.length)) {
        fail(std::string(what) + " refer to tensor " + std::to_string(t) + " of " +
             std::to_string(tensors.length));
      }
    }
  };
  model.inputs_ = scalars<int32_t>(g, subgraph_f::kInputs, kMaxOpArity, "subgraph inputs");
  model.outputs_ = scalars<int32_t>(g, subgraph_f::kOutputs, kMaxOpArity, "subgraph outputs");
  check_list(model.inputs_, false, "subgraph inputs");
  check_list(model.outputs_, false, "subgraph outputs");

  const Vector operators = vector(g, subgraph_f::kOperators, 4, "operators");
  spend(size_t{operators.length} * sizeof(Operator));
  model.operators_.resize(operators.length);
  for (uint32_t i = 0; i < operators.length; ++i) {
    Operator& op = model.operators_[i];
    parse_operator(table_in(operators, i, "operator"), codes_.size(), op);
    check_list(op.inputs, true, "operator inputs");
    check_list(op.outputs, false, "operator outputs");
  }

  model.floats_.resize(model.tensors_.size());
  model.float_counts_.resize(model.tensors_.size(), 0);
  for (size_t i = 0; i < model.tensors_.size(); ++i) {
    const Tensor& t = model.tensors_[i];
    const std::vector<uint8_t>& data = model.buffers_[t.buffer];
    if (t.type != TensorType::kFloat32 || data.empty()) continue;
    spend(data.size());
    model.float_counts_[i] = data.size() / 4;
    model.floats_[i].resize(model.float_counts_[i] + TfliteModel::kTailPadding / 4, 0.0f);
    std::memcpy(model.floats_[i].data(), data.data(), data.size());
  }
  std::vector<Operator> kept;
  for (Operator& op : model.operators_) {
    if (op.code == op::kDequantize && op.inputs.size() == 1 && op.outputs.size() == 1 &&
        op.inputs[0] >= 0 && model.tensors_[op.inputs[0]].type == TensorType::kFloat16 &&
        model.tensors_[op.outputs[0]].type == TensorType::kFloat32 &&
        model.is_constant(op.inputs[0])) {
      const std::vector<uint8_t>& data = model.buffers_[model.tensors_[op.inputs[0]].buffer];
      const int32_t out = op.outputs[0];
      if (model.num_elements(out) != data.size() / 2) fail("DEQUANTIZE changes the tensor size");
      spend(data.size() * 2);
      const size_t n = data.size() / 2;
      model.float_counts_[out] = n;
      model.floats_[out].assign(n + TfliteModel::kTailPadding / 4, 0.0f);
      for (size_t k = 0; k < n; ++k) {
        uint16_t h;
        std::memcpy(&h, data.data() + 2 * k, 2);
        model.floats_[out][k] = half_to_float(h);
      }
      ++model.folded_dequantize_;
    } else {
      kept.push_back(std::move(op));
    }
  }
  model.operators_ = std::move(kept);
  return model;
}

TfliteModel TfliteModel::from_bytes(std::span<const uint8_t> bytes) {
  return TfliteParser(bytes).parse();
}

TfliteModel TfliteModel::from_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("TFLite model: cannot open '" + path + "'");
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)),
                             std::istreambuf_iterator<char>());
  if (file.bad()) throw std::runtime_error("TFLite model: cannot read '" + path + "'");
  try {
    return from_bytes(bytes);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(e.what()) + " [" + path + "]");
  }
}

void TfliteModel::check_tensor_index(int32_t t, const char* what) const {
  if (t < 0 || static_cast<size_t>(t) >= tensors_.size()) {
    throw std::out_of_range(std::string(what) + ": no tensor " + std::to_string(t));
  }
}

bool TfliteModel::is_constant(int32_t t) const {
  check_tensor_index(t, "is_constant");
  return float_counts_[t] != 0 || !buffers_[tensors_[t].buffer].empty();
}

std::span<const float> TfliteModel::constant_floats(int32_t t) const {
  check_tensor_index(t, "constant_floats");
  return {floats_[t].data(), float_counts_[t]};
}

std::vector<int64_t> TfliteModel::constant_ints(int32_t t) const {
  check_tensor_index(t, "constant_ints");
  const Tensor& tensor = tensors_[t];
  const std::vector<uint8_t>& data = buffers_[tensor.buffer];
  if (data.empty() || (tensor.type != TensorType::kInt32 && tensor.type != TensorType::kInt64)) {
    throw std::runtime_error("TFLite model: tensor '" + tensor.name +
                             "' is not a constant integer tensor");
  }
  std::vector<int64_t> out;
  if (tensor.type == TensorType::kInt32) {
    for (size_t i = 0; i + 4 <= data.size(); i += 4) {
      int32_t v;
      std::memcpy(&v, data.data() + i, 4);
      out.push_back(v);
    }
  } else {
    for (size_t i = 0; i + 8 <= data.size(); i += 8) {
      int64_t v;
      std::memcpy(&v, data.data() + i, 8);
      out.push_back(v);
    }
  }
  return out;
}

size_t TfliteModel::num_elements(int32_t t) const {
  check_tensor_index(t, "num_elements");
  size_t n = 1;
  for (int32_t d : tensors_[t].shape) n *= static_cast<size_t>(d);
  return n;
}

std::string builtin_op_name(int32_t code) {
  const OpInfo* info = find_op(code);
  return info ? info->name : "op#" + std::to_string(code);
}

}  // namespace handflow::mp
