// XNNPACK runtime for parsed TFLite models: see xnn_model.hpp. TFLite's NHWC activations, OHWI
// convolution filters, 1HWO depthwise filters and [out, in] fully connected weights are exactly
// the layouts XNNPACK's NHWC subgraph nodes take, so constants are handed over without copies.
#include "plugins/mediapipe_hands/xnn_model.hpp"

#include <xnnpack.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace handflow::mp {
namespace {

[[noreturn]] void fail(const std::string& message) {
  throw std::runtime_error("XNNPACK model: " + message);
}

void check(xnn_status status, const std::string& what) {
  if (status != xnn_status_success) {
    fail(what + " failed (xnn_status " + std::to_string(static_cast<int>(status)) + ")");
  }
}

void initialize_xnnpack() {
  // Never deinitialized: other runtimes may exist until exit.
  static std::once_flag once;
  static xnn_status status = xnn_status_uninitialized;
  std::call_once(once, [] { status = xnn_initialize(nullptr); });
  check(status, "xnn_initialize");
}

std::vector<size_t> dims_of(const std::vector<int32_t>& shape) {
  return std::vector<size_t>(shape.begin(), shape.end());
}

size_t product(const std::vector<int32_t>& shape, size_t begin = 0, size_t end = SIZE_MAX) {
  size_t n = 1;
  for (size_t i = begin; i < std::min(end, shape.size()); ++i) n *= static_cast<size_t>(shape[i]);
  return n;
}

std::pair<float, float> activation_range(Activation a, const std::string& where) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  switch (a) {
    case Activation::kNone:
      return {-kInf, kInf};
    case Activation::kRelu:
      return {0.0f, kInf};
    case Activation::kReluN1To1:
      return {-1.0f, 1.0f};
    case Activation::kRelu6:
      return {0.0f, 6.0f};
    default:
      fail(where + ": fused activation " + std::to_string(static_cast<int>(a)) + " is unsupported");
  }
}

// Output size of a TFLite SAME/VALID window (64-bit: a hostile file may hold huge values).
int64_t window_output(int64_t in, int64_t k, int64_t stride, int64_t dilation, Padding p) {
  const int64_t effective = (k - 1) * dilation + 1;
  return p == Padding::kSame ? (in + stride - 1) / stride
                             : (in >= effective ? (in - effective) / stride + 1 : 0);
}

// Translates the operators into an XNNPACK subgraph (here, not in the header, to keep xnnpack.h
// away from the users of XnnModel).
class XnnGraphBuilder {
 public:
  XnnGraphBuilder(const TfliteModel& m, std::vector<std::vector<float>>& scratch)
      : m_(m),
        scratch_(scratch),
        ids_(m.tensors().size(), XNN_INVALID_VALUE_ID),
        ready_(m.tensors().size(), false) {
    for (int32_t t : m.inputs()) ready_[t] = true;
  }
  ~XnnGraphBuilder() {
    if (subgraph_) xnn_delete_subgraph(subgraph_);
  }

  void start(const std::vector<int32_t>& externals) {
    check(xnn_create_subgraph(static_cast<uint32_t>(externals.size()), 0, &subgraph_),
          "xnn_create_subgraph");
    for (size_t i = 0; i < externals.size(); ++i) external_id_[externals[i]] = i;
  }
  void add(const Operator& op, size_t index);
  xnn_subgraph_t subgraph() const { return subgraph_; }
  bool ready(int32_t t) const { return ready_.at(t); }
  uint32_t external_id(int32_t t) const { return static_cast<uint32_t>(external_id_.at(t)); }

 private:
  uint32_t value(int32_t t);
  // An operator's input: must be a constant, a model input or an earlier operator's output.
  uint32_t input_value(int32_t t) {
    if (!ready_.at(t) && !m_.is_constant(t)) {
      fail("tensor '" + tensor(t).name + "' is read before any operator writes it");
    }
    return value(t);
  }
  // An operator's output: written once, never a constant.
  uint32_t output_value(int32_t t) {
    if (ready_.at(t) || m_.is_constant(t)) {
      fail("tensor '" + tensor(t).name + "' is written twice or is a constant");
    }
    ready_[t] = true;
    return value(t);
  }
  uint32_t internal(const std::vector<size_t>& dims, const float* data);
  uint32_t bias_or_zeros(const Operator& op, size_t channels);
  const Tensor& tensor(int32_t t) const { return m_.tensors().at(t); }
  void expect_shape(int32_t t, const std::vector<int32_t>& shape, const std::string& where) const {
    if (tensor(t).shape != shape) fail(where + ": output shape differs from the computed one");
  }
  std::vector<int32_t> broadcast(int32_t a, int32_t b, const std::string& where) const;
  void expect_rank(int32_t t, size_t rank, const std::string& where) const {
    if (tensor(t).shape.size() != rank) {
      fail(where + ": tensor '" + tensor(t).name + "' should have rank " + std::to_string(rank));
    }
  }
  void window(const Operator& op, const std::string& where, int32_t kh, int32_t kw,
              int32_t channels, uint32_t& flags) const;

  const TfliteModel& m_;
  std::vector<std::vector<float>>& scratch_;
  std::vector<uint32_t> ids_;
  std::vector<bool> ready_;
  std::map<int32_t, size_t> external_id_;
  xnn_subgraph_t subgraph_ = nullptr;
};

uint32_t XnnGraphBuilder::value(int32_t t) {
  if (ids_.at(t) != XNN_INVALID_VALUE_ID) return ids_[t];
  const Tensor& info = tensor(t);
  const float* data = nullptr;
  if (m_.is_constant(t)) {
    const auto floats = m_.constant_floats(t);
    if (floats.empty()) fail("constant tensor '" + info.name + "' is not float32/float16");
    data = floats.data();
  } else if (info.type != TensorType::kFloat32) {
    fail("tensor '" + info.name + "' is not float32 (only float models are supported)");
  }
  uint32_t external = XNN_INVALID_VALUE_ID, flags = 0;
  if (auto it = external_id_.find(t); it != external_id_.end()) {
    external = static_cast<uint32_t>(it->second);
    const auto& in = m_.inputs();
    flags = std::find(in.begin(), in.end(), t) != in.end() ? XNN_VALUE_FLAG_EXTERNAL_INPUT
                                                           : XNN_VALUE_FLAG_EXTERNAL_OUTPUT;
  }
  const std::vector<size_t> dims = dims_of(info.shape);
  check(xnn_define_tensor_value(subgraph_, xnn_datatype_fp32, dims.size(), dims.data(), data,
                                external, flags, &ids_[t]),
        "defining tensor '" + info.name + "'");
  return ids_[t];
}

// Numpy broadcasting of two tensors' shapes, as ADD applies it.
std::vector<int32_t> XnnGraphBuilder::broadcast(int32_t a, int32_t b,
                                                const std::string& where) const {
  std::vector<int32_t> out = tensor(a).shape, other = tensor(b).shape;
  if (out.size() < other.size()) std::swap(out, other);
  for (size_t i = 0; i < other.size(); ++i) {
    int32_t& d = out[out.size() - other.size() + i];
    if (other[i] == d || other[i] == 1) continue;
    if (d != 1) fail(where + ": input shapes do not broadcast");
    d = other[i];
  }
  return out;
}

uint32_t XnnGraphBuilder::internal(const std::vector<size_t>& dims, const float* data) {
  uint32_t id = XNN_INVALID_VALUE_ID;
  check(xnn_define_tensor_value(subgraph_, xnn_datatype_fp32, dims.size(), dims.data(), data,
                                XNN_INVALID_VALUE_ID, 0, &id),
        "defining an internal tensor");
  return id;
}

uint32_t XnnGraphBuilder::bias_or_zeros(const Operator& op, size_t channels) {
  if (op.inputs.size() > 2 && op.inputs[2] >= 0) {
    if (m_.num_elements(op.inputs[2]) != channels) fail("bias size does not match the filter");
    return input_value(op.inputs[2]);
  }
  // Convolutions in this XNNPACK version want a bias tensor.
  scratch_.emplace_back(channels + TfliteModel::kTailPadding / 4, 0.0f);
  return internal({channels}, scratch_.back().data());
}

// Checks the window's output shape against the file (XNNPACK sizes its buffers from the file's
// shapes) and picks XNNPACK's SAME-padding flag.
void XnnGraphBuilder::window(const Operator& op, const std::string& where, int32_t kh, int32_t kw,
                             int32_t channels, uint32_t& flags) const {
  const OpOptions& o = op.options;
  const auto& in = tensor(op.inputs[0]).shape;
  const auto oh = int32_t(window_output(in[1], kh, o.stride_h, o.dilation_h, o.padding));
  const auto ow = int32_t(window_output(in[2], kw, o.stride_w, o.dilation_w, o.padding));
  expect_shape(op.outputs[0], {in[0], oh, ow, channels}, where);
  flags = o.padding == Padding::kSame ? XNN_FLAG_TENSORFLOW_SAME_PADDING : 0;
}

void XnnGraphBuilder::add(const Operator& op, size_t index) {
  const std::string where =
      "operator " + std::to_string(index) + " (" + builtin_op_name(op.code) + ")";
  const OpOptions& o = op.options;
  auto need_io = [&](size_t min_in, size_t max_in) {
    if (op.inputs.size() < min_in || op.inputs.size() > max_in || op.outputs.size() != 1 ||
        op.inputs[0] < 0 || (min_in > 1 && op.inputs[1] < 0)) {
      fail(where + ": unexpected number of inputs or outputs");
    }
  };
  for (int32_t t : op.outputs) {
    if (std::find(op.inputs.begin(), op.inputs.end(), t) != op.inputs.end()) {
      fail(where + ": an output is also an input");
    }
  }
  const std::string call = "xnn_define for " + where;
  uint32_t flags = 0;
  switch (op.code) {
    case op::kConv2d: {
      need_io(2, 3);
      expect_rank(op.inputs[0], 4, where);
      expect_rank(op.inputs[1], 4, where);
      const auto& f = tensor(op.inputs[1]).shape;  // [out, kh, kw, in / groups]
      const int32_t in_c = tensor(op.inputs[0]).shape[3];
      if (f[3] <= 0 || in_c % f[3] != 0 || f[0] % (in_c / f[3]) != 0) {
        fail(where + ": filter channels do not divide the input channels");
      }
      const uint32_t groups = static_cast<uint32_t>(in_c / f[3]);
      window(op, where, f[1], f[2], f[0], flags);
      const auto [lo, hi] = activation_range(o.activation, where);
      check(xnn_define_convolution_2d(subgraph_, 0, 0, 0, 0, f[1], f[2], o.stride_h, o.stride_w,
                                      o.dilation_h, o.dilation_w, groups, f[3], f[0] / groups, lo,
                                      hi, input_value(op.inputs[0]), input_value(op.inputs[1]),
                                      bias_or_zeros(op, f[0]), output_value(op.outputs[0]), flags),
            call);
      break;
    }
    case op::kDepthwiseConv2d: {
      need_io(2, 3);
      expect_rank(op.inputs[0], 4, where);
      expect_rank(op.inputs[1], 4, where);
      const auto& f = tensor(op.inputs[1]).shape;  // [1, kh, kw, in * multiplier]
      const int32_t in_c = tensor(op.inputs[0]).shape[3];
      if (f[0] != 1 || in_c <= 0 || f[3] % in_c != 0) {
        fail(where + ": filter shape does not fit the input channels");
      }
      window(op, where, f[1], f[2], f[3], flags);
      const auto [lo, hi] = activation_range(o.activation, where);
      check(xnn_define_depthwise_convolution_2d(subgraph_, 0, 0, 0, 0, f[1], f[2], o.stride_h,
                                                o.stride_w, o.dilation_h, o.dilation_w, f[3] / in_c,
                                                in_c, lo, hi, input_value(op.inputs[0]),
                                                input_value(op.inputs[1]), bias_or_zeros(op, f[3]),
                                                output_value(op.outputs[0]), flags),
            call);
      break;
    }
    case op::kMaxPool2d:
    case op::kAveragePool2d: {
      need_io(1, 1);
      expect_rank(op.inputs[0], 4, where);
      window(op, where, o.filter_h, o.filter_w, tensor(op.inputs[0]).shape[3], flags);
      const auto [lo, hi] = activation_range(o.activation, where);
      const uint32_t in = input_value(op.inputs[0]), out = output_value(op.outputs[0]);
      check(op.code == op::kMaxPool2d
                ? xnn_define_max_pooling_2d(subgraph_, 0, 0, 0, 0, o.filter_h, o.filter_w,
                                            o.stride_h, o.stride_w, 1, 1, lo, hi, in, out, flags)
                : xnn_define_average_pooling_2d(subgraph_, 0, 0, 0, 0, o.filter_h, o.filter_w,
                                                o.stride_h, o.stride_w, lo, hi, in, out, flags),
            call);
      break;
    }
    case op::kAdd: {
      need_io(2, 2);
      expect_shape(op.outputs[0], broadcast(op.inputs[0], op.inputs[1], where), where);
      const auto [lo, hi] = activation_range(o.activation, where);
      check(xnn_define_add2(subgraph_, lo, hi, input_value(op.inputs[0]), input_value(op.inputs[1]),
                            output_value(op.outputs[0]), 0),
            call);
      break;
    }
    case op::kMean: {
      // Only the spatial mean of NHWC tensors (global average pooling) appears in these models.
      need_io(2, 2);
      expect_rank(op.inputs[0], 4, where);
      auto axes = m_.constant_ints(op.inputs[1]);
      for (auto& a : axes) a = a < 0 ? a + 4 : a;
      std::sort(axes.begin(), axes.end());
      if (axes != std::vector<int64_t>{1, 2}) fail(where + ": only a mean over H and W works");
      const auto& in = tensor(op.inputs[0]).shape;
      const std::vector<size_t> pooled = {size_t(in[0]), 1, 1, size_t(in[3])};
      expect_shape(op.outputs[0],
                   o.keep_dims ? std::vector<int32_t>{in[0], 1, 1, in[3]}
                               : std::vector<int32_t>{in[0], in[3]},
                   where);
      constexpr float kInf = std::numeric_limits<float>::infinity();
      const uint32_t out = output_value(op.outputs[0]);
      // XNNPACK's pooling output is 4D; keep_dims=false needs a reshape to the file's shape.
      const uint32_t target = o.keep_dims ? out : internal(pooled, nullptr);
      check(xnn_define_global_average_pooling_2d(subgraph_, -kInf, kInf, input_value(op.inputs[0]),
                                                 target, 0),
            call);
      if (!o.keep_dims) {
        const auto dims = dims_of(tensor(op.outputs[0]).shape);
        check(xnn_define_static_reshape(subgraph_, dims.size(), dims.data(), target, out, 0),
              call + " (reshape)");
      }
      break;
    }
    case op::kFullyConnected: {
      need_io(2, 3);
      expect_rank(op.inputs[1], 2, where);
      const auto& f = tensor(op.inputs[1]).shape;  // [out, in]
      const auto& in = tensor(op.inputs[0]).shape;
      if (in.empty() || f[1] <= 0 || m_.num_elements(op.inputs[0]) % size_t(f[1]) != 0) {
        fail(where + ": input size is not a multiple of the weights' input size");
      }
      std::vector<int32_t> expected = {int32_t(m_.num_elements(op.inputs[0]) / f[1]), f[0]};
      if (o.keep_num_dims) {
        expected = in;
        expected.back() = f[0];
      }
      expect_shape(op.outputs[0], expected, where);
      const auto [lo, hi] = activation_range(o.activation, where);
      const uint32_t bias = op.inputs.size() > 2 && op.inputs[2] >= 0 ? input_value(op.inputs[2])
                                                                      : XNN_INVALID_VALUE_ID;
      // TFLite flattens the input to [-1, in] unless keep_num_dims is set.
      flags = o.keep_num_dims ? 0 : XNN_FLAG_TENSORFLOW_RESHAPE_2D;
      check(xnn_define_fully_connected(subgraph_, lo, hi, input_value(op.inputs[0]),
                                       input_value(op.inputs[1]), bias, output_value(op.outputs[0]),
                                       flags),
            call);
      break;
    }
    case op::kLogistic:
      need_io(1, 1);
      expect_shape(op.outputs[0], tensor(op.inputs[0]).shape, where);
      check(
          xnn_define_sigmoid(subgraph_, input_value(op.inputs[0]), output_value(op.outputs[0]), 0),
          call);
      break;
    case op::kPrelu: {
      // TFLite stores the slope broadcastable, e.g. [1, 1, C]; XNNPACK wants [C].
      need_io(2, 2);
      expect_rank(op.inputs[0], 4, where);
      expect_shape(op.outputs[0], tensor(op.inputs[0]).shape, where);
      const size_t channels = static_cast<size_t>(tensor(op.inputs[0]).shape[3]);
      const auto slope = m_.constant_floats(op.inputs[1]);
      if (slope.size() != channels) fail(where + ": slope must be per channel");
      check(xnn_define_prelu(subgraph_, input_value(op.inputs[0]),
                             internal({channels}, slope.data()), output_value(op.outputs[0]), 0),
            call);
      break;
    }
    case op::kPad: {
      need_io(2, 2);
      const auto& in = tensor(op.inputs[0]).shape;
      const auto pads = m_.constant_ints(op.inputs[1]);  // [rank, 2]: before, after
      if (in.size() > XNN_MAX_TENSOR_DIMS || pads.size() != 2 * in.size()) {
        fail(where + ": paddings do not match the input rank");
      }
      std::vector<size_t> pre(in.size()), post(in.size());
      for (size_t d = 0; d < in.size(); ++d) {
        if (pads[2 * d] < 0 || pads[2 * d + 1] < 0) fail(where + ": negative padding");
        pre[d] = static_cast<size_t>(pads[2 * d]);
        post[d] = static_cast<size_t>(pads[2 * d + 1]);
        if (in[d] + pre[d] + post[d] != size_t(tensor(op.outputs[0]).shape.at(d))) {
          fail(where + ": padded shape differs from the file's output shape");
        }
      }
      check(
          xnn_define_static_constant_pad(subgraph_, pre.data(), post.data(), 0.0f,
                                         input_value(op.inputs[0]), output_value(op.outputs[0]), 0),
          call);
      break;
    }
    case op::kResizeBilinear: {
      need_io(2, 2);
      expect_rank(op.inputs[0], 4, where);
      const auto size = m_.constant_ints(op.inputs[1]);
      const auto& in = tensor(op.inputs[0]).shape;
      const auto& out = tensor(op.outputs[0]).shape;
      if (size.size() != 2 || size[0] < 1 || size[1] < 1 || size[0] > INT32_MAX ||
          size[1] > INT32_MAX) {
        fail(where + ": invalid size input");
      }
      expect_shape(op.outputs[0], {in[0], int32_t(size[0]), int32_t(size[1]), in[3]}, where);
      if (o.align_corners && o.half_pixel_centers) fail(where + ": contradictory options");
      // XNNPACK's default is half-pixel centres; the legacy mode is TF's original resize.
      flags = o.align_corners        ? XNN_FLAG_ALIGN_CORNERS
              : o.half_pixel_centers ? 0
                                     : XNN_FLAG_TENSORFLOW_LEGACY_MODE;
      check(
          xnn_define_static_resize_bilinear_2d(subgraph_, out[1], out[2], input_value(op.inputs[0]),
                                               output_value(op.outputs[0]), flags),
          call);
      break;
    }
    case op::kReshape: {
      // The output tensor's shape is authoritative (the shape input may hold a -1).
      need_io(1, 2);
      if (m_.num_elements(op.inputs[0]) != m_.num_elements(op.outputs[0])) {
        fail(where + ": element count changes");
      }
      const auto dims = dims_of(tensor(op.outputs[0]).shape);
      check(xnn_define_static_reshape(subgraph_, dims.size(), dims.data(),
                                      input_value(op.inputs[0]), output_value(op.outputs[0]), 0),
            call);
      break;
    }
    default: {
      std::string name = builtin_op_name(op.code);
      if (op.code == op::kCustom) name += " '" + op.custom_code + "'";
      fail(where + ": operator " + name + " is not supported by this runtime");
    }
  }
}

}  // namespace

XnnModel::XnnModel(TfliteModel model, int num_threads)
    : model_(std::move(model)), num_threads_(std::max(1, num_threads)) {
  try {
    build();
  } catch (...) {
    if (runtime_) xnn_delete_runtime(runtime_);
    if (pool_) pthreadpool_destroy(pool_);
    throw;
  }
}

XnnModel::~XnnModel() {
  if (runtime_) xnn_delete_runtime(runtime_);
  if (pool_) pthreadpool_destroy(pool_);
}

std::unique_ptr<XnnModel> XnnModel::from_file(const std::string& path, int num_threads) {
  return std::make_unique<XnnModel>(TfliteModel::from_file(path), num_threads);
}

void XnnModel::build() {
  initialize_xnnpack();
  const auto& ops = model_.operators();
  const auto& tensors = model_.tensors();
  auto make_buffer = [&](int32_t t) {
    Buffer b;
    b.tensor = t;
    b.size = model_.num_elements(t);
    b.data.assign(b.size + XNN_EXTRA_BYTES / sizeof(float), 0.0f);
    return b;
  };
  auto contains = [](const std::vector<int32_t>& v, int32_t t) {
    return std::find(v.begin(), v.end(), t) != v.end();
  };

  // Only operators that feed an output run: XNNPACK gives a value nobody reads no memory, and
  // its producer would then write through a null pointer.
  std::vector<bool> live(ops.size(), false);
  std::set<int32_t> needed(model_.outputs().begin(), model_.outputs().end());
  for (size_t i = ops.size(); i-- > 0;) {
    for (int32_t t : ops[i].outputs) live[i] = live[i] || needed.count(t);
    if (live[i]) needed.insert(ops[i].inputs.begin(), ops[i].inputs.end());
  }

  // Concatenations run on the host after XNNPACK, so nothing XNNPACK runs may consume them.
  std::set<int32_t> host_tensors, concat_sources;
  for (size_t i = 0; i < ops.size(); ++i) {
    const Operator& op = ops[i];
    if (!live[i]) continue;
    if (op.code == op::kConcatenation) {
      if (op.outputs.size() != 1 || op.inputs.empty()) fail("malformed CONCATENATION");
      if (op.options.activation != Activation::kNone) fail("CONCATENATION with an activation");
      for (int32_t t : op.inputs) {
        if (t < 0 || model_.is_constant(t)) fail("CONCATENATION of a constant is unsupported");
        if (!host_tensors.count(t)) concat_sources.insert(t);
      }
      if (!host_tensors.insert(op.outputs[0]).second) fail("a tensor is concatenated twice");
      continue;
    }
    for (int32_t t : op.inputs) {
      if (host_tensors.count(t)) {
        fail("operator " + std::to_string(i) + " (" + builtin_op_name(op.code) +
             ") consumes a CONCATENATION result; only final concatenations are supported");
      }
    }
    for (int32_t t : op.outputs) {
      if (host_tensors.count(t)) fail("a CONCATENATION result is overwritten");
    }
  }
  const std::set<int32_t> inputs(model_.inputs().begin(), model_.inputs().end());
  const std::set<int32_t> outputs(model_.outputs().begin(), model_.outputs().end());
  if (inputs.size() != model_.inputs().size() || outputs.size() != model_.outputs().size()) {
    fail("the model lists an input or output twice");
  }

  for (int32_t t : model_.inputs()) {
    if (model_.is_constant(t) || tensors[t].type != TensorType::kFloat32) {
      fail("model input '" + tensors[t].name + "' is not a float32 activation");
    }
    inputs_.push_back(make_buffer(t));
  }
  std::vector<int32_t> externals = model_.inputs();
  for (int32_t t : model_.outputs()) {
    outputs_.push_back(make_buffer(t));
    if (!host_tensors.count(t) && !contains(externals, t)) externals.push_back(t);
  }
  for (int32_t t : concat_sources) {
    if (contains(externals, t)) continue;
    host_only_.push_back(make_buffer(t));
    externals.push_back(t);
  }

  XnnGraphBuilder builder(model_, scratch_);
  builder.start(externals);
  for (size_t i = 0; i < ops.size(); ++i) {
    if (live[i] && ops[i].code != op::kConcatenation) builder.add(ops[i], i);
  }
  for (int32_t t : externals) {
    if (!builder.ready(t)) fail("no operator computes tensor '" + tensors[t].name + "'");
  }
  if (num_threads_ > 1) {
    pool_ = pthreadpool_create(static_cast<size_t>(num_threads_));
    if (!pool_) fail("cannot create a thread pool of " + std::to_string(num_threads_));
  }
  check(xnn_create_runtime_v2(builder.subgraph(), pool_, 0, &runtime_), "xnn_create_runtime_v2");

  std::vector<xnn_external_value> bindings;
  for (int32_t t : externals) bindings.push_back({builder.external_id(t), buffer_for(t)});
  check(xnn_setup_runtime(runtime_, bindings.size(), bindings.data()), "xnn_setup_runtime");

  for (size_t i = 0; i < ops.size(); ++i) {
    const Operator& op = ops[i];
    if (!live[i] || op.code != op::kConcatenation) continue;
    HostConcat c;
    c.inputs = op.inputs;
    c.output = op.outputs[0];
    const auto& out = tensors[c.output].shape;
    const int32_t rank = static_cast<int32_t>(out.size());
    const int32_t axis = op.options.axis < 0 ? op.options.axis + rank : op.options.axis;
    if (axis < 0 || axis >= rank) fail("CONCATENATION axis out of range");
    c.outer = product(out, 0, axis);
    size_t total = 0;
    for (int32_t t : c.inputs) {
      const auto& s = tensors[t].shape;
      if (s.size() != out.size() || product(s, 0, axis) != c.outer ||
          product(s, axis + 1) != product(out, axis + 1)) {
        fail("CONCATENATION inputs do not fit the output shape");
      }
      c.inner_sizes.push_back(product(s, axis));
      total += c.inner_sizes.back();
    }
    if (total != product(out, axis)) fail("CONCATENATION sizes do not add up");
    if (!buffer_for(c.output)) {
      host_only_.push_back(make_buffer(c.output));  // an intermediate of chained concatenations
    }
    concats_.push_back(std::move(c));
  }
  // Buffers stay put from here on (vectors moved inside their lists keep their storage).
  for (HostConcat& c : concats_) {
    c.destination = buffer_for(c.output);
    for (int32_t t : c.inputs) c.sources.push_back(buffer_for(t));
  }
}

float* XnnModel::buffer_for(int32_t tensor) {
  return const_cast<float*>(std::as_const(*this).buffer_for(tensor));
}

const float* XnnModel::buffer_for(int32_t tensor) const {
  for (const auto* list : {&inputs_, &outputs_, &host_only_}) {
    for (const Buffer& b : *list) {
      if (b.tensor == tensor) return b.data.data();
    }
  }
  return nullptr;
}

const std::vector<int32_t>& XnnModel::input_shape(size_t i) const {
  return model_.tensors()[inputs_.at(i).tensor].shape;
}

const std::vector<int32_t>& XnnModel::output_shape(size_t i) const {
  return model_.tensors()[outputs_.at(i).tensor].shape;
}

void XnnModel::set_input(size_t i, const float* data) {
  Buffer& b = inputs_.at(i);
  std::memcpy(b.data.data(), data, b.size * sizeof(float));
}

std::span<float> XnnModel::input(size_t i) {
  Buffer& b = inputs_.at(i);
  return {b.data.data(), b.size};
}

void XnnModel::invoke() {
  check(xnn_invoke_runtime(runtime_), "xnn_invoke_runtime");
  for (const HostConcat& c : concats_) {
    float* out = c.destination;
    for (size_t o = 0; o < c.outer; ++o) {
      for (size_t k = 0; k < c.sources.size(); ++k) {
        const float* in = c.sources[k] + o * c.inner_sizes[k];
        out = std::copy(in, in + c.inner_sizes[k], out);
      }
    }
  }
}

std::span<const float> XnnModel::output(size_t i) const {
  const Buffer& b = outputs_.at(i);
  return {b.data.data(), b.size};
}

}  // namespace handflow::mp
