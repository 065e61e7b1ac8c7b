// Checks the XNNPACK translation against a naive reference interpreter written from TFLite's
// documented kernel semantics (SAME padding split, half-pixel bilinear resize, PAD, MEAN,
// RESHAPE, host CONCATENATION...): both run the real models on the same input and must agree.
// This is what catches a wrong layout or flag, which a plausible-looking output would not.
// Also: an operator this runtime lacks is a clear error when the model is built.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>

#include "plugins/mediapipe_hands/xnn_model.hpp"
#include "tests/mediapipe/test_support.hpp"

namespace handflow::mp {
namespace {

using Values = std::vector<std::vector<float>>;

// Before-padding of a TFLite SAME/VALID window (the remainder goes after).
int pad_before(int in, int out, int k, int stride, int dilation, Padding p) {
  if (p == Padding::kValid) return 0;
  const int total = (out - 1) * stride + (k - 1) * dilation + 1 - in;
  return std::max(total, 0) / 2;
}

float activate(float v, Activation a) {
  switch (a) {
    case Activation::kRelu:
      return std::max(v, 0.0f);
    case Activation::kRelu6:
      return std::clamp(v, 0.0f, 6.0f);
    case Activation::kReluN1To1:
      return std::clamp(v, -1.0f, 1.0f);
    default:
      return v;
  }
}

// Runs the model op by op on plain vectors.
class Reference {
 public:
  explicit Reference(const TfliteModel& m) : m_(m), v_(m.tensors().size()) {
    for (size_t t = 0; t < v_.size(); ++t) {
      const auto c = m.constant_floats(static_cast<int32_t>(t));
      v_[t].assign(c.begin(), c.end());
    }
  }
  std::vector<float>& value(int32_t t) { return v_[t]; }
  void run() {
    for (const Operator& op : m_.operators()) step(op);
  }

 private:
  const std::vector<int32_t>& shape(int32_t t) const { return m_.tensors()[t].shape; }
  void step(const Operator& op);
  void window_op(const Operator& op);

  const TfliteModel& m_;
  Values v_;
};

// CONV_2D, DEPTHWISE_CONV_2D, MAX_POOL_2D, AVERAGE_POOL_2D on NHWC with batch 1.
void Reference::window_op(const Operator& op) {
  const OpOptions& o = op.options;
  const auto& is = shape(op.inputs[0]);
  const auto& os = shape(op.outputs[0]);
  const int ih = is[1], iw = is[2], ic = is[3], oh = os[1], ow = os[2], oc = os[3];
  const bool conv = op.code == op::kConv2d, depthwise = op.code == op::kDepthwiseConv2d;
  const bool pooling = !conv && !depthwise;
  const auto& fs =
      pooling ? std::vector<int32_t>{1, o.filter_h, o.filter_w, 1} : shape(op.inputs[1]);
  const int kh = fs[1], kw = fs[2];
  const int pt = pad_before(ih, oh, kh, o.stride_h, o.dilation_h, o.padding);
  const int pl = pad_before(iw, ow, kw, o.stride_w, o.dilation_w, o.padding);
  const auto& in = v_[op.inputs[0]];
  const float* filter = pooling ? nullptr : v_[op.inputs[1]].data();
  const bool has_bias = !pooling && op.inputs.size() > 2 && op.inputs[2] >= 0;
  auto& out = v_[op.outputs[0]];
  out.assign(size_t(oh) * ow * oc, 0.0f);
  for (int y = 0; y < oh; ++y) {
    for (int x = 0; x < ow; ++x) {
      for (int c = 0; c < oc; ++c) {
        float acc = has_bias ? v_[op.inputs[2]][c] : 0.0f;
        if (op.code == op::kMaxPool2d) acc = -INFINITY;
        int count = 0;
        for (int ky = 0; ky < kh; ++ky) {
          for (int kx = 0; kx < kw; ++kx) {
            const int sy = y * o.stride_h - pt + ky * o.dilation_h;
            const int sx = x * o.stride_w - pl + kx * o.dilation_w;
            if (sy < 0 || sy >= ih || sx < 0 || sx >= iw) continue;
            const float* px = &in[(size_t(sy) * iw + sx) * ic];
            ++count;
            if (conv) {  // filter OHWI
              const float* f = filter + ((size_t(c) * kh + ky) * kw + kx) * ic;
              for (int k = 0; k < ic; ++k) acc += px[k] * f[k];
            } else if (depthwise) {  // filter 1HWO, output channel c reads input c / multiplier
              acc += px[c / (oc / ic)] * filter[(size_t(ky) * kw + kx) * oc + c];
            } else if (op.code == op::kMaxPool2d) {
              acc = std::max(acc, px[c]);
            } else {
              acc += px[c];
            }
          }
        }
        if (op.code == op::kAveragePool2d) acc /= std::max(count, 1);
        out[(size_t(y) * ow + x) * oc + c] = activate(acc, o.activation);
      }
    }
  }
}

void Reference::step(const Operator& op) {
  const OpOptions& o = op.options;
  auto& out = v_[op.outputs[0]];
  const size_t n = m_.num_elements(op.outputs[0]);
  switch (op.code) {
    case op::kConv2d:
    case op::kDepthwiseConv2d:
    case op::kMaxPool2d:
    case op::kAveragePool2d:
      return window_op(op);
    case op::kAdd: {  // same shapes, or the second input broadcast along the last dimension
      const auto& a = v_[op.inputs[0]];
      const auto& b = v_[op.inputs[1]];
      out.resize(n);
      for (size_t i = 0; i < n; ++i) out[i] = activate(a[i] + b[i % b.size()], o.activation);
      return;
    }
    case op::kPrelu: {
      const auto& a = v_[op.inputs[0]];
      const auto& s = v_[op.inputs[1]];
      out.resize(n);
      for (size_t i = 0; i < n; ++i) out[i] = a[i] >= 0 ? a[i] : a[i] * s[i % s.size()];
      return;
    }
    case op::kLogistic:
      out.resize(n);
      for (size_t i = 0; i < n; ++i) out[i] = 1.0f / (1.0f + std::exp(-v_[op.inputs[0]][i]));
      return;
    case op::kMean: {  // over H and W of NHWC
      const auto& is = shape(op.inputs[0]);
      const size_t hw = size_t(is[1]) * is[2], c = is[3];
      out.assign(c, 0.0f);
      for (size_t p = 0; p < hw; ++p) {
        for (size_t k = 0; k < c; ++k) out[k] += v_[op.inputs[0]][p * c + k] / hw;
      }
      return;
    }
    case op::kFullyConnected: {  // weights [out, in]
      const auto& w = v_[op.inputs[1]];
      const size_t units = shape(op.inputs[1])[0], depth = shape(op.inputs[1])[1];
      const size_t rows = m_.num_elements(op.inputs[0]) / depth;
      out.assign(rows * units, 0.0f);
      for (size_t r = 0; r < rows; ++r) {
        for (size_t u = 0; u < units; ++u) {
          float acc = op.inputs.size() > 2 && op.inputs[2] >= 0 ? v_[op.inputs[2]][u] : 0.0f;
          for (size_t k = 0; k < depth; ++k)
            acc += v_[op.inputs[0]][r * depth + k] * w[u * depth + k];
          out[r * units + u] = activate(acc, o.activation);
        }
      }
      return;
    }
    case op::kReshape:
      out = v_[op.inputs[0]];
      return;
    case op::kPad: {  // 4D, zeros
      const auto pads = m_.constant_ints(op.inputs[1]);
      const auto& is = shape(op.inputs[0]);
      const auto& os = shape(op.outputs[0]);
      out.assign(n, 0.0f);
      for (int y = 0; y < is[1]; ++y) {
        for (int x = 0; x < is[2]; ++x) {
          for (int c = 0; c < is[3]; ++c) {
            const size_t dst = ((y + pads[2]) * size_t(os[2]) + x + pads[4]) * os[3] + c + pads[6];
            out[dst] = v_[op.inputs[0]][(size_t(y) * is[2] + x) * is[3] + c];
          }
        }
      }
      return;
    }
    case op::kResizeBilinear: {  // TFLite's reference: half-pixel or legacy
      const auto& is = shape(op.inputs[0]);
      const auto& os = shape(op.outputs[0]);
      const auto& in = v_[op.inputs[0]];
      out.assign(n, 0.0f);
      auto source = [&](int d, int in_size, int out_size, int& lo, int& hi) {
        const float scale = float(in_size) / out_size;
        const float s = o.half_pixel_centers ? (d + 0.5f) * scale - 0.5f : d * scale;
        lo = std::max(int(std::floor(s)), 0);
        hi = std::min(int(std::ceil(s)), in_size - 1);
        return s - std::floor(s);
      };
      const int c = is[3];
      for (int y = 0; y < os[1]; ++y) {
        int y0, y1;
        const float fy = source(y, is[1], os[1], y0, y1);
        for (int x = 0; x < os[2]; ++x) {
          int x0, x1;
          const float fx = source(x, is[2], os[2], x0, x1);
          for (int k = 0; k < c; ++k) {
            auto at = [&](int yy, int xx) { return in[(size_t(yy) * is[2] + xx) * c + k]; };
            out[(size_t(y) * os[2] + x) * c + k] =
                at(y0, x0) * (1 - fy) * (1 - fx) + at(y0, x1) * (1 - fy) * fx +
                at(y1, x0) * fy * (1 - fx) + at(y1, x1) * fy * fx;
          }
        }
      }
      return;
    }
    case op::kConcatenation: {  // along axis 1 of [1, n, k] tensors, as the palm model does
      out.clear();
      for (int32_t t : op.inputs) out.insert(out.end(), v_[t].begin(), v_[t].end());
      return;
    }
    default:
      FAIL() << "reference lacks " << builtin_op_name(op.code);
  }
}

void compare_with_reference(const std::string& path) {
  const TfliteModel parsed = TfliteModel::from_file(path);
  Reference reference(parsed);
  XnnModel model(TfliteModel::from_file(path), 1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  auto input = model.input();
  for (float& v : input) v = uniform(rng);
  reference.value(parsed.inputs()[0]).assign(input.begin(), input.end());
  reference.run();
  model.invoke();
  for (size_t o = 0; o < parsed.outputs().size(); ++o) {
    const auto& want = reference.value(parsed.outputs()[o]);
    const auto got = model.output(o);
    ASSERT_EQ(want.size(), got.size()) << "output " << o;
    double worst = 0, scale = 0;
    for (size_t i = 0; i < got.size(); ++i) {
      worst = std::max(worst, double(std::abs(want[i] - got[i])));
      scale = std::max(scale, double(std::abs(want[i])));
    }
    EXPECT_LE(worst, 1e-3 * std::max(scale, 1.0))
        << "output " << o << " of " << path << ": max |diff| " << worst;
  }
}

TEST(ReferenceOps, LandmarkLiteMatchesNaiveInterpreter) {
  HANDFLOW_REQUIRE_MODEL(path, "hand_landmark_lite.tflite");
  compare_with_reference(path);
}

TEST(ReferenceOps, PalmLiteMatchesNaiveInterpreter) {
  HANDFLOW_REQUIRE_MODEL(path, "palm_detection_lite.tflite");
  compare_with_reference(path);
}

TEST(ReferenceOps, PalmFullMatchesNaiveInterpreter) {
  HANDFLOW_REQUIRE_MODEL(path, "palm_detection_full.tflite");
  compare_with_reference(path);
}

std::vector<uint8_t> read_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <typename T>
T read_at(const std::vector<uint8_t>& bytes, size_t pos) {
  if (pos + sizeof(T) > bytes.size()) throw std::out_of_range("read_at");
  T value;
  std::memcpy(&value, bytes.data() + pos, sizeof(T));
  return value;
}

// Offset of the builtin_code field of the model's first operator code, found by hand.
size_t first_opcode_field(const std::vector<uint8_t>& bytes) {
  auto field = [&](size_t table, int id) -> size_t {
    const size_t vtable = table - read_at<int32_t>(bytes, table);
    const auto offset = read_at<uint16_t>(bytes, vtable + 4 + 2 * id);
    return offset ? table + offset : 0;
  };
  auto follow = [&](size_t pos) { return pos + read_at<uint32_t>(bytes, pos); };
  const size_t codes = follow(field(read_at<uint32_t>(bytes, 0), 1));  // Model.operator_codes
  return field(follow(codes + 4), 3);                                  // [0].builtin_code
}

TEST(XnnModelErrors, RejectsAnUnsupportedOperator) {
  HANDFLOW_REQUIRE_MODEL(path, "hand_landmark_lite.tflite");
  std::vector<uint8_t> bytes = read_model(path);
  const size_t pos = first_opcode_field(bytes);
  ASSERT_NE(pos, 0u);
  const int32_t kSquaredDifference = 99;
  std::memcpy(bytes.data() + pos, &kSquaredDifference, 4);
  try {
    XnnModel model(TfliteModel::from_bytes(bytes), 1);
    FAIL() << "a model with an unsupported operator was built";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("op#99 is not supported"), std::string::npos) << e.what();
  }
}

// Regression: one operator input byte changed (tensor 119 -> 118) leaves a branch whose result
// nobody reads; XNNPACK asserted on it before dead operators were dropped.
TEST(XnnModelErrors, DropsOperatorsWhoseResultIsUnused) {
  HANDFLOW_REQUIRE_MODEL(path, "hand_landmark_lite.tflite");
  std::vector<uint8_t> bytes = read_model(path);
  constexpr size_t kInputIndexByte = 2034020;  // in the sha256-pinned file
  ASSERT_GT(bytes.size(), kInputIndexByte);
  ASSERT_EQ(bytes[kInputIndexByte], 119);
  bytes[kInputIndexByte] = 118;
  XnnModel model(TfliteModel::from_bytes(bytes), 1);
  model.invoke();
  for (float v : model.output(0)) EXPECT_TRUE(std::isfinite(v));
}

// Parseable but damaged models either build and run or throw std::runtime_error.
TEST(XnnModelErrors, SurvivesDamagedModels) {
  HANDFLOW_REQUIRE_MODEL(path, "palm_detection_lite.tflite");
  const std::vector<uint8_t> full = read_model(path);
  std::mt19937 rng(11);
  int built = 0;
  for (int round = 0; round < 60; ++round) {
    std::vector<uint8_t> bytes = full;
    for (int k = 0; k < 3; ++k) {  // the subgraph's tables are in the last 64 KB
      bytes[full.size() - 1 - rng() % std::min<size_t>(full.size(), 65536)] ^= 1u << (rng() % 8);
    }
    try {
      XnnModel model(TfliteModel::from_bytes(bytes), 1);
      model.invoke();
      ++built;
    } catch (const std::runtime_error&) {
    }
  }
  EXPECT_GT(built, 0);
}

}  // namespace
}  // namespace handflow::mp
