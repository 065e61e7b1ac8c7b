// The finger-count evaluation's scoring (nodes/eval/finger_count_metrics.*) on constructed cases,
// subhi's real labels.csv read in full, and its split: no graph or test chooses anything on a
// held-out set (sign-digits, subhi for counting; Padova b and c for skin).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "nodes/eval/finger_count_metrics.hpp"
#include "tests/common/test_data.hpp"

namespace {

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::filesystem::path kSource = HANDFLOW_SOURCE_DIR;

}  // namespace

TEST(FingerCountEval, MissedHandsCountAsWrongAndErrorsOnlyOverFoundHands) {
  hf::eval::CountScore s;
  s.add(3, 3);
  s.add(2, 4);
  s.add(5, std::nullopt);
  s.add(0, 0);
  EXPECT_EQ(s.labelled, 4);
  EXPECT_DOUBLE_EQ(s.accuracy(), 0.5);
  EXPECT_DOUBLE_EQ(s.detection_rate(), 0.75);
  EXPECT_DOUBLE_EQ(s.mae(), 2.0 / 3);
  hf::eval::CountScore none;
  none.add(1, std::nullopt);
  EXPECT_TRUE(std::isnan(none.mae()));
  EXPECT_EQ(hf::eval::largest_hand(nullptr), std::nullopt);
}

TEST(FingerCountEval, TheHandOfABoxIsTheOneCentredInItOverlappingMost) {
  hf::FingerCounts c;
  c.hands.push_back({cv::Rect(0, 0, 40, 40), 2, {}, {}});
  c.hands.push_back({cv::Rect(100, 100, 60, 60), 4, {}, {}});
  c.hands.push_back({cv::Rect(110, 110, 20, 20), 1, {}, {}});
  EXPECT_EQ(hf::eval::hand_in_box(&c, cv::Rect(90, 90, 80, 80)), 4);  // both centred: larger one
  EXPECT_EQ(hf::eval::hand_in_box(&c, cv::Rect(0, 0, 30, 30)), 2);
  EXPECT_EQ(hf::eval::hand_in_box(&c, cv::Rect(300, 300, 30, 30)), std::nullopt);
  EXPECT_EQ(hf::eval::largest_hand(&c), 4);
}

TEST(FingerCountEval, MaskIou) {
  cv::Mat a = cv::Mat::zeros(10, 10, CV_8UC1), b = a.clone();
  a(cv::Rect(0, 0, 4, 10)).setTo(255);
  b(cv::Rect(2, 0, 4, 10)).setTo(1);
  EXPECT_DOUBLE_EQ(hf::eval::mask_iou(a, b), 20.0 / 60);
  EXPECT_DOUBLE_EQ(hf::eval::mask_iou(cv::Mat::zeros(3, 3, CV_8UC1), cv::Mat::zeros(3, 3, CV_8UC1)),
                   1.0);
}

TEST(FingerCountEval, BadLabelLinesNameTheLine) {
  const auto p = std::filesystem::temp_directory_path() / "hf_finger_labels_test.csv";
  std::ofstream(p) << "filename,width,height,class,xmin,ymin,xmax,ymax\na.jpg,8,6,2-hand,1,2,5,6\n"
                      "b.jpg,8,6,hand,1,2,5,6\n";
  try {
    hf::eval::read_box_labels(p);
    FAIL() << "a class without a count was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  std::ofstream(p) << "filename,width,height,class,xmin,ymin,xmax,ymax\na.jpg,8,6,2-hand,1,2,5,6\n";
  const auto l = hf::eval::read_box_labels(p);
  ASSERT_EQ(l.at("a.jpg").size(), 1u);
  EXPECT_EQ(l.at("a.jpg")[0].box, cv::Rect(1, 2, 4, 4));
  EXPECT_EQ(l.at("a.jpg")[0].count, 2);
  std::filesystem::remove(p);
}

TEST(FingerCountEval, ReadsEverySubhiLabelAndEveryLabelledImageExists) {
  HF_REQUIRE_DATA(root, "hands/finger-count/subhi");
  const auto labels = hf::eval::read_box_labels(root / "labels.csv");
  size_t boxes = 0;
  for (const auto& [name, b] : labels) {
    EXPECT_TRUE(std::filesystem::exists(root / name)) << name;
    boxes += b.size();
  }
  HF_REQUIRE_COUNT(boxes, 61, "subhi labelled boxes");
  size_t images = 0;
  for (const auto& e : std::filesystem::directory_iterator(root))
    images += e.path().extension() == ".jpg";
  HF_REQUIRE_COUNT(images, 50, "subhi images");
}

// The split (README "Finger counting"): parameters are chosen on epsrc and Padova subset a. No
// graph of the counting chains and no test may read a held-out set to choose anything; only the
// evaluation (nodes/eval/finger_count_eval.cpp) and the Padova evaluation graph, which scores
// every image, name them.
TEST(FingerCountEval, NoGraphOrTestNamesAHeldOutSet) {
  const char* held_out[] = {"sign-digits", "sign_digits", "subhi"};
  for (const char* g : {"graphs/finger_count.yaml", "graphs/finger_count.mediapipe.yaml"}) {
    const std::string text = read_text(kSource / g);
    ASSERT_FALSE(text.empty()) << g;
    EXPECT_NE(text.find("finger-count/epsrc"), std::string::npos) << g << " runs on epsrc";
    for (const char* h : held_out) EXPECT_EQ(text.find(h), std::string::npos) << g << ": " << h;
  }
  // The Padova graph leaves box_skin_mask at its defaults (nothing chosen per subset).
  const std::string padova = read_text(kSource / "graphs/finger_count.skin_padova.yaml");
  const size_t skin = padova.find("type: box_skin_mask");
  ASSERT_NE(skin, std::string::npos);
  EXPECT_EQ(padova.substr(skin, padova.find("- id:", skin) - skin).find("params"),
            std::string::npos);
  int scanned = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(kSource / "tests")) {
    if (!e.is_regular_file() || e.path().extension() != ".cpp") continue;
    if (e.path().filename() == "finger_count_eval_test.cpp") continue;  // this test names them
    ++scanned;
    const std::string text = read_text(e.path());
    for (const char* h : {"finger-count/sign-digits", "finger-count/subhi", "skin-masks/rgb/1",
                          "skin-masks/rgb/2", "skin-masks/rgb/3"})
      EXPECT_EQ(text.find(h), std::string::npos) << e.path() << " names " << h;
  }
  EXPECT_GT(scanned, 50);
}
