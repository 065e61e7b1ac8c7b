// SHA-256 and the checked loading of model files (plugins/mediapipe_hands/model_files.hpp): known
// test vectors, the real models pass, a copied-and-altered or truncated copy, a missing file and an
// unlisted name are rejected with a message naming the file and the fetch script.
#include "plugins/mediapipe_hands/model_files.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "plugins/mediapipe_hands/sha256.hpp"
#include "tests/mediapipe/test_support.hpp"

namespace handflow::mp {
namespace {

std::string hex_of(const std::string& s) {
  return sha256_hex({reinterpret_cast<const uint8_t*>(s.data()), s.size()});
}

TEST(Sha256, MatchesFipsTestVectors) {
  EXPECT_EQ(hex_of(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(hex_of("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(hex_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(hex_of(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Fed in uneven pieces: the same digest.
  const std::string text(1000, 'x');
  Sha256 s;
  for (size_t i = 0, n = 1; i < text.size(); i += n, n = n % 97 + 1)
    s.update({reinterpret_cast<const uint8_t*>(text.data()) + i, std::min(n, text.size() - i)});
  std::string hex;
  for (uint8_t b : s.finish()) {
    char buf[3];
    std::snprintf(buf, sizeof buf, "%02x", b);
    hex += buf;
  }
  EXPECT_EQ(hex, hex_of(text));
}

TEST(ModelFiles, DigestsAreCompiledInFromModelsSha256) {
  std::ifstream in(HANDFLOW_SOURCE_DIR "/plugins/mediapipe_hands/models.sha256");
  ASSERT_TRUE(in);
  std::string digest, name;
  int n = 0;
  while (in >> digest >> name) {
    EXPECT_EQ(expected_digest(name), digest) << name;
    ++n;
  }
  EXPECT_EQ(n, 4);
  EXPECT_EQ(known_model_digests().size(), 4u);
  EXPECT_EQ(expected_digest("other.tflite"), "");
}

class AlteredModel : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("mp_model_files_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST_F(AlteredModel, RealModelPassesAlteredCopyTruncatedCopyAndMissingFileFail) {
  HANDFLOW_REQUIRE_MODEL(path, "hand_landmark_lite.tflite");
  const auto bytes = read_verified_model(path);
  EXPECT_GT(bytes.size(), 1000000u);

  const auto copy = dir_ / "hand_landmark_lite.tflite";
  std::filesystem::copy_file(path, copy);
  EXPECT_NO_THROW(load_verified_model(dir_.string(), "hand_landmark_lite.tflite", 1));
  {  // flip one byte in the middle of the weights
    std::fstream f(copy, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(bytes.size() / 2));
    f.put(static_cast<char>(bytes[bytes.size() / 2] ^ 0x01));
  }
  std::string e =
      error_of([&] { load_verified_model(dir_.string(), "hand_landmark_lite.tflite", 1); });
  EXPECT_NE(e.find(copy.string()), std::string::npos) << e;
  EXPECT_NE(e.find("sha256"), std::string::npos) << e;
  EXPECT_NE(e.find("scripts/fetch_mediapipe_models.sh"), std::string::npos) << e;

  std::filesystem::resize_file(copy, bytes.size() - 100);
  e = error_of([&] { read_verified_model(copy); });
  EXPECT_NE(e.find("sha256"), std::string::npos) << e;

  std::filesystem::remove(copy);
  e = error_of([&] { load_verified_model(dir_.string(), "hand_landmark_lite.tflite", 1); });
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
  EXPECT_NE(e.find(copy.string()), std::string::npos) << e;
  EXPECT_NE(e.find("scripts/fetch_mediapipe_models.sh"), std::string::npos) << e;

  // A correct file under a name the digest list does not know.
  const auto other = dir_ / "renamed.tflite";
  std::filesystem::copy_file(path, other);
  e = error_of([&] { read_verified_model(other); });
  EXPECT_NE(e.find("not listed"), std::string::npos) << e;
}

}  // namespace
}  // namespace handflow::mp
