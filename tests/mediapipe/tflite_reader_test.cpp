// Tests of the TFLite reader: the real MediaPipe models parse into the expected graphs, and
// empty, truncated, corrupted or randomly damaged files are rejected with a clear
// std::runtime_error instead of crashing (run this binary under AddressSanitizer too).
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <set>

#include "plugins/mediapipe_hands/tflite_model.hpp"
#include "tests/mediapipe/test_support.hpp"

namespace handflow::mp {
namespace {

std::vector<uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The error text of parsing bytes, or "" when it parsed.
std::string parse_error(const std::vector<uint8_t>& bytes) {
  try {
    TfliteModel::from_bytes(bytes);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

std::set<std::string> op_names(const TfliteModel& m) {
  std::set<std::string> names;
  for (const Operator& op : m.operators()) names.insert(builtin_op_name(op.code));
  return names;
}

TEST(TfliteReader, ParsesHandLandmarkLite) {
  HANDFLOW_REQUIRE_MODEL(path, "hand_landmark_lite.tflite");
  const TfliteModel m = TfliteModel::from_file(path);
  ASSERT_EQ(m.inputs().size(), 1u);
  EXPECT_EQ(m.tensors()[m.inputs()[0]].shape, (std::vector<int32_t>{1, 224, 224, 3}));
  ASSERT_EQ(m.outputs().size(), 4u);
  EXPECT_EQ(m.num_elements(m.outputs()[0]), 63u);
  EXPECT_EQ(m.num_elements(m.outputs()[1]), 1u);
  EXPECT_EQ(m.num_elements(m.outputs()[2]), 1u);
  EXPECT_EQ(m.num_elements(m.outputs()[3]), 63u);
  EXPECT_GT(m.folded_dequantize_ops(), 50);
  EXPECT_EQ(op_names(m),
            (std::set<std::string>{"ADD", "CONV_2D", "DEPTHWISE_CONV_2D", "FULLY_CONNECTED",
                                   "LOGISTIC", "MAX_POOL_2D", "MEAN"}));
  // Weights were float16: after folding, the first convolution's filter reads as float32.
  const Operator& conv = m.operators().front();
  ASSERT_EQ(conv.code, op::kConv2d);
  EXPECT_EQ(m.tensors()[conv.inputs[1]].shape, (std::vector<int32_t>{24, 3, 3, 3}));
  const auto filter = m.constant_floats(conv.inputs[1]);
  ASSERT_EQ(filter.size(), 24u * 3 * 3 * 3);
  float sum = 0;
  for (float v : filter) sum += std::abs(v);
  EXPECT_GT(sum, 1.0f);
  EXPECT_LT(sum, 1e4f);
  EXPECT_EQ(conv.options.stride_h, 2);
  EXPECT_EQ(conv.options.activation, Activation::kRelu6);
}

TEST(TfliteReader, ParsesPalmDetectionLite) {
  HANDFLOW_REQUIRE_MODEL(path, "palm_detection_lite.tflite");
  const TfliteModel m = TfliteModel::from_file(path);
  EXPECT_EQ(m.tensors()[m.inputs()[0]].shape, (std::vector<int32_t>{1, 192, 192, 3}));
  ASSERT_EQ(m.outputs().size(), 2u);
  EXPECT_EQ(m.tensors()[m.outputs()[0]].shape, (std::vector<int32_t>{1, 2016, 18}));
  EXPECT_EQ(m.tensors()[m.outputs()[1]].shape, (std::vector<int32_t>{1, 2016, 1}));
  EXPECT_EQ(op_names(m),
            (std::set<std::string>{"ADD", "CONCATENATION", "CONV_2D", "DEPTHWISE_CONV_2D",
                                   "MAX_POOL_2D", "PAD", "PRELU", "RESHAPE", "RESIZE_BILINEAR"}));
  for (const Operator& op : m.operators()) {
    if (op.code == op::kResizeBilinear) {
      EXPECT_TRUE(op.options.half_pixel_centers);
    } else if (op.code == op::kConcatenation) {
      EXPECT_EQ(op.options.axis, 1);
    } else if (op.code == op::kPad) {
      EXPECT_EQ(m.constant_ints(op.inputs[1]).size(), 8u);
    }
  }
}

TEST(TfliteReader, RejectsEmptyFile) {
  EXPECT_NE(parse_error({}).find("empty"), std::string::npos);
  const std::string path = ::testing::TempDir() + "/handflow_empty.tflite";
  std::ofstream(path, std::ios::binary).close();
  try {
    TfliteModel::from_file(path);
    FAIL() << "an empty file parsed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(TfliteReader, RejectsMissingFileAndWrongIdentifier) {
  EXPECT_THROW(TfliteModel::from_file("/nonexistent/model.tflite"), std::runtime_error);
  std::vector<uint8_t> bytes = {16, 0, 0, 0, 'N', 'O', 'P', 'E', 0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_NE(parse_error(bytes).find("TFL3"), std::string::npos);
}

TEST(TfliteReader, RejectsTruncatedFile) {
  HANDFLOW_REQUIRE_MODEL(path, "hand_landmark_lite.tflite");
  const std::vector<uint8_t> full = read_bytes(path);
  ASSERT_TRUE(parse_error(full).empty());
  // The root table sits near the start and the buffers fill the rest: cutting anywhere must fail.
  for (size_t keep : {size_t{7}, size_t{12}, size_t{100}, full.size() / 2, full.size() - 1}) {
    const std::vector<uint8_t> cut(full.begin(), full.begin() + keep);
    const std::string error = parse_error(cut);
    EXPECT_FALSE(error.empty()) << "a file cut to " << keep << " bytes parsed";
    EXPECT_NE(error.find("TFLite model"), std::string::npos) << error;
  }
  const std::string error = parse_error({full.begin(), full.begin() + full.size() / 2});
  EXPECT_NE(error.find("outside"), std::string::npos) << error;
}

TEST(TfliteReader, RejectsCorruptedOffsets) {
  HANDFLOW_REQUIRE_MODEL(path, "hand_landmark_lite.tflite");
  const std::vector<uint8_t> full = read_bytes(path);
  auto with_u32 = [&](size_t pos, uint32_t value) {
    std::vector<uint8_t> bytes = full;
    std::memcpy(bytes.data() + pos, &value, 4);
    return bytes;
  };
  // Root offset beyond the end of the file.
  std::string error = parse_error(with_u32(0, 0xfffffff0u));
  EXPECT_NE(error.find("outside"), std::string::npos) << error;
  // Root table's vtable offset pointing before the start of the file.
  uint32_t root;
  std::memcpy(&root, full.data(), 4);
  error = parse_error(with_u32(root, 0x7fffffffu));
  EXPECT_NE(error.find("vtable"), std::string::npos) << error;
  // Words of the buffer table (file start) and of the subgraph (file end) replaced by a huge
  // offset or length: no crash, errors only.
  int rejected = 0, tried = 0;
  for (size_t pos = 0; pos + 4 <= full.size(); pos += pos < 512 ? 4 : 4 * 97) {
    if (pos >= 512 && pos < full.size() - 40000) pos = full.size() - 40000;
    ++tried;
    if (!parse_error(with_u32(pos, 0x7ffffff0u)).empty()) ++rejected;
  }
  EXPECT_GT(tried, 200);
  EXPECT_GT(rejected, tried / 4);
}

TEST(TfliteReader, SurvivesRandomDamage) {
  HANDFLOW_REQUIRE_MODEL(path, "hand_landmark_lite.tflite");
  const std::vector<uint8_t> full = read_bytes(path);
  // The converter puts the buffer table first and the subgraph (tensors, operators) last, with
  // the weights in between: damage the two metadata ends, a few bytes at a time. Parsing must
  // either succeed or throw std::runtime_error.
  std::mt19937 rng(7);
  const size_t head = std::min<size_t>(full.size(), 8192);
  const size_t tail = std::min<size_t>(full.size(), 65536);
  int rejected = 0;
  for (int round = 0; round < 200; ++round) {
    std::vector<uint8_t> bytes = full;
    for (int k = 0; k < 4; ++k) {
      const size_t pos = rng() % 2 ? rng() % head : full.size() - 1 - rng() % tail;
      bytes[pos] = static_cast<uint8_t>(rng());
    }
    if (!parse_error(bytes).empty()) ++rejected;
  }
  EXPECT_GT(rejected, 10);  // the damage did reach the metadata
}

}  // namespace
}  // namespace handflow::mp
