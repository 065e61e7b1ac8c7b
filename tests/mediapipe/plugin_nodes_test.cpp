// The MediaPipe hands plugin through the engine: it loads like any plugin and registers its three
// nodes; on real TI1K images the palm detector's hand rectangle contains the labelled hand box's
// centre and the landmark chain puts the index tip near the label; tracking, re-detection and the
// region filter; a graph file loads the plugin through its `plugins:` key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "core/graph_config.hpp"
#include "core/mat.hpp"
#include "core/node_runner.hpp"
#include "core/plugin.hpp"
#include "core/scheduler.hpp"
#include "nodes/screen/screen_types.hpp"
#include "nodes/types/hand_types.hpp"
#include "plugins/mediapipe_hands/mp_types.hpp"
#include "tests/mediapipe/test_support.hpp"

namespace handflow::mp {
namespace {

const std::string kPlugin = std::string(HANDFLOW_PLUGIN_DIR) + "/mediapipe_hands.so";

class MediapipePlugin : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { hf::load_plugin(kPlugin); }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

TEST_F(MediapipePlugin, RegistersItsNodes) {
  for (const char* n : {"mp_palm_detector", "mp_hand_landmarks", "mp_index_fingertip"})
    EXPECT_NE(hf::Registry::global().find(n), nullptr) << n;
  hf::load_plugin(kPlugin);  // twice is harmless
}

TEST_F(MediapipePlugin, MissingModelFolderIsAClearErrorAtOpen) {
  hf::NodeRunner r("type: mp_palm_detector\nparams: { model_dir: /nonexistent/mp_models }");
  r.set("image", cv::Mat(64, 64, CV_8UC3, cv::Scalar(0, 0, 0)));
  try {
    r.step();
    FAIL() << "no error";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/nonexistent/mp_models/palm_detection_lite.tflite"), std::string::npos) << m;
    EXPECT_NE(m.find("fetch_mediapipe_models.sh"), std::string::npos) << m;
  }
}

TEST_F(MediapipePlugin, PalmsAndLandmarksOnTi1kImages) {
  HANDFLOW_REQUIRE_MODEL(palm_model, "palm_detection_lite.tflite");
  const auto dir = testing::data_dir() / "hands" / "ti1k";
  HANDFLOW_REQUIRE_DATA(dir);
  const auto labels = testing::read_ti1k_labels(dir / "labels.txt");
  ASSERT_EQ(labels.size(), 120u);
  // The detector at MediaPipe's default threshold (0.5) for the palm check; the landmark chain as
  // graphs/egocentric_swipe.mediapipe_real.yaml runs it (permissive palms, presence as the check,
  // three landmark re-crops, no tracking between unrelated images, TI1K's tip convention).
  hf::NodeRunner palm("type: mp_palm_detector");
  hf::NodeRunner palm_low("type: mp_palm_detector\nparams: { score_threshold: 0.1 }");
  hf::NodeRunner hand("type: mp_hand_landmarks\nparams: { tracking: false, refine: 3 }");
  hf::NodeRunner tip("type: mp_index_fingertip\nparams: { tip_along: -0.16, tip_across: 0.12 }");
  int detected = 0, centre_inside = 0;
  std::vector<double> err, err_adapted;
  for (const auto& l : labels) {
    const cv::Mat img = cv::imread((dir / "images" / l.name).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << l.name;
    palm.set("image", img);
    palm.step();
    const hf::Packet palms = palm.output("palms");
    const auto* p = palms.get_if<PalmDetections>();
    ASSERT_NE(p, nullptr) << "no skip input: the detector always emits a list";
    const cv::Point2f centre(0.5f * (l.x0 + l.x1) * img.cols, 0.5f * (l.y0 + l.y1) * img.rows);
    if (!p->palms.empty()) {
      ++detected;
      centre_inside += p->palms[0].rect.contains(centre);
    }
    palm_low.set("image", img);
    palm_low.step();
    hand.set("image", img);
    hand.set("palms", palm_low.output("palms"));
    hand.step();
    const auto* h = hand.get<hf::HandLandmarks>("landmarks");
    const cv::Point2f truth(l.index_x * img.cols, l.index_y * img.rows);
    err.push_back(h ? cv::norm(cv::Point2f(h->points[8].x, h->points[8].y) - truth)
                    : std::hypot(img.cols, img.rows));
    tip.set("landmarks", hand.output("landmarks"));
    tip.step();
    const auto* t = tip.get<hf::Fingertip>("tip");
    EXPECT_EQ(t != nullptr, h != nullptr) << l.name << ": a tip for every hand";
    err_adapted.push_back(t ? cv::norm(t->point - truth) : std::hypot(img.cols, img.rows));
  }
  std::printf(
      "[ti1k] mp_palm_detector: %d of %zu images with a palm (score >= 0.5), hand rect "
      "holds the labelled box centre in %d; landmarks: median index tip error %.2f px, %zu within "
      "20 px; TI1K's tip convention (tip_along -0.16, tip_across 0.12): median %.2f px\n",
      detected, labels.size(), centre_inside, median(err),
      static_cast<size_t>(std::count_if(err.begin(), err.end(), [](double e) { return e < 20; })),
      median(err_adapted));
  // The lite palm model scores many of TI1K's pointing hands (palm cut by the border) below 0.5
  // (see landmark_model_test: 86 of 120 above 0.5); every palm it does report must be the hand.
  EXPECT_GE(detected, 60);
  EXPECT_EQ(centre_inside, detected);
  // Misses count as the image diagonal (800 px). Tolerance 12 px: TI1K marks the tip a few px
  // inside the finger, where the model puts it at the end (the median is ~8 px here).
  EXPECT_LT(median(err), 12.0);
  // The label-convention adapter moves the point onto TI1K's tip: better than landmark 8 by a
  // clear margin (median ~5.4 px here; 8 px leaves room for other XNNPACK builds).
  EXPECT_LT(median(err_adapted), median(err) - 1.0);
  EXPECT_LT(median(err_adapted), 8.0);
  const auto within = std::count_if(err.begin(), err.end(), [](double e) { return e < 20; });
  EXPECT_GE(within, 84) << "at least 70% of the tips within 20 px";
}

TEST_F(MediapipePlugin, TracksWithoutPalmsAndLosesAnEmptyImage) {
  HANDFLOW_REQUIRE_MODEL(palm_model, "palm_detection_lite.tflite");
  const auto dir = testing::data_dir() / "hands" / "ti1k";
  HANDFLOW_REQUIRE_DATA(dir);
  const cv::Mat img = cv::imread((dir / "images" / "TI1K_IMAGE_0001.jpg").string());
  ASSERT_FALSE(img.empty());
  hf::NodeRunner palm("type: mp_palm_detector\nparams: { score_threshold: 0.1 }");
  hf::NodeRunner hand("type: mp_hand_landmarks");
  palm.set("image", img);
  palm.step();
  hand.set("image", img);
  hand.set("palms", palm.output("palms"));
  hand.step();
  const auto* first = hand.get<hf::HandLandmarks>("landmarks");
  ASSERT_NE(first, nullptr);
  const hf::HandLandmarks a = *first;
  // Next frame, same image, no palms: the tracked crop finds the same hand.
  hand.set("image", img);
  hand.set("palms", hf::Packet::empty({}));
  hand.step();
  const auto* b = hand.get<hf::HandLandmarks>("landmarks");
  ASSERT_NE(b, nullptr) << "tracking lost on an unchanged image";
  EXPECT_LT(cv::norm(cv::Point2f(a.points[8].x, a.points[8].y) -
                     cv::Point2f(b->points[8].x, b->points[8].y)),
            8.0);
  // A grey frame: presence drops, no landmarks, and tracking stops (then no crop at all).
  const cv::Mat grey(img.size(), CV_8UC3, cv::Scalar(128, 128, 128));
  hand.set("image", grey);
  hand.set("palms", hf::Packet::empty({}));
  hand.step();
  EXPECT_EQ(hand.get<hf::HandLandmarks>("landmarks"), nullptr);
  EXPECT_NE(hand.get<HandRect>("rect"), nullptr) << "it did try the tracked crop";
  hand.set("image", img);
  hand.set("palms", hf::Packet::empty({}));
  hand.step();
  EXPECT_EQ(hand.get<HandRect>("rect"), nullptr) << "no crop after the hand was lost";
  // The detector skips frames where landmarks arrive on `skip`.
  palm.set("image", img);
  palm.set("skip", a);
  palm.step();
  EXPECT_TRUE(palm.output("palms").empty());
}

TEST_F(MediapipePlugin, MaxHandsFindsEachHandOnceAndTheLandmarkCount) {
  HANDFLOW_REQUIRE_MODEL(palm_model, "palm_detection_lite.tflite");
  const auto dir = testing::data_dir() / "hands" / "ti1k";
  HANDFLOW_REQUIRE_DATA(dir);
  const cv::Mat one = cv::imread((dir / "images" / "TI1K_IMAGE_0001.jpg").string());
  ASSERT_FALSE(one.empty());
  cv::Mat two;
  cv::hconcat(one, one, two);  // the same hand twice, side by side
  const auto hands_in = [](const cv::Mat& img) {
    hf::NodeRunner palm("type: mp_palm_detector\nparams: { score_threshold: 0.1, max_palms: 8 }");
    hf::NodeRunner hand(
        "type: mp_hand_landmarks\nparams: { tracking: false, refine: 1, max_hands: 4 }");
    palm.set("image", img);
    palm.step();
    hand.set("image", img);
    hand.set("palms", palm.output("palms"));
    hand.step();
    const auto* list = hand.get<hf::HandLandmarksList>("hands");
    const auto* first = hand.get<hf::HandLandmarks>("landmarks");
    if (list && first) {
      EXPECT_EQ(list->hands.front().points[8], first->points[8]);
    }
    return list ? list->hands : std::vector<hf::HandLandmarks>{};
  };
  // Several palms of one hand (a permissive threshold gives more than one) are one hand.
  EXPECT_EQ(hands_in(one).size(), 1u);
  const auto both = hands_in(two);
  ASSERT_EQ(both.size(), 2u);
  const float x0 = both[0].points[0].x, x1 = both[1].points[0].x;
  EXPECT_NEAR(std::abs(x0 - x1), one.cols, 0.05 * one.cols);  // one in each half
}

TEST_F(MediapipePlugin, TryFlippedRecoversAPalmDetectedUpsideDown) {
  HANDFLOW_REQUIRE_MODEL(palm_model, "palm_detection_lite.tflite");
  const auto dir = testing::data_dir() / "hands" / "ti1k";
  HANDFLOW_REQUIRE_DATA(dir);
  const cv::Mat img = cv::imread((dir / "images" / "TI1K_IMAGE_0001.jpg").string());
  ASSERT_FALSE(img.empty());
  hf::NodeRunner palm("type: mp_palm_detector\nparams: { score_threshold: 0.1 }");
  palm.set("image", img);
  palm.step();
  const auto* found = palm.get<PalmDetections>("palms");
  ASSERT_TRUE(found && !found->palms.empty());
  const PalmDetection right = found->palms.front();
  // The same palm as if the detector had taken it for a hand pointing the other way: rotation
  // + 180 degrees, the crop shifted half a box to the other side (palm_to_hand_rect's rule).
  PalmDetections wrong = *found;
  PalmDetection& w = wrong.palms.front();
  w.rect = palm_box_to_hand_rect(w.box, right.rect.rotation + static_cast<float>(CV_PI));
  // The two crops' centres lie one palm box apart (each shifted half a box, 2.6 boxes wide).
  ASSERT_NEAR(cv::norm(w.rect.center - right.rect.center), right.rect.width / 2.6, 1.0);

  hf::NodeRunner flip("type: mp_hand_landmarks\nparams: { tracking: false, try_flipped: true }");
  flip.set("image", img);
  flip.set("palms", wrong);
  flip.step();
  ASSERT_NE(flip.get<hf::HandLandmarks>("landmarks"), nullptr);
  const auto* used = flip.get<HandRect>("rect");
  ASSERT_NE(used, nullptr);
  // The crop that held the hand is the right way up again (to the detector's own rectangle).
  EXPECT_LT(cv::norm(used->center - right.rect.center), 1.0);
  EXPECT_NEAR(std::remainder(used->rotation - right.rect.rotation, 2 * CV_PI), 0.0, 1e-3);

  hf::NodeRunner straight("type: mp_hand_landmarks\nparams: { tracking: false }");
  straight.set("image", img);
  straight.set("palms", *found);
  straight.step();
  const auto* a = straight.get<hf::HandLandmarks>("landmarks");
  const auto* b = flip.get<hf::HandLandmarks>("landmarks");
  ASSERT_NE(a, nullptr);
  EXPECT_LT(cv::norm(cv::Point2f(a->points[8].x, a->points[8].y) -
                     cv::Point2f(b->points[8].x, b->points[8].y)),
            2.0)
      << "the flipped retry runs the model on the detector's own crop";
}

TEST_F(MediapipePlugin, MinExtensionDropsATipFoldedIntoTheFist) {
  hf::HandLandmarks h;  // wrist at the origin, middle knuckle (9) 100 px up: palm length 100
  for (int i = 0; i < 21; ++i) h.points[i] = {0.0f, -5.0f * i, 0.0f};
  h.points[0] = {0, 0, 0};
  h.points[9] = {0, -100, 0};
  h.points[5] = {-20, -95, 0};
  h.points[7] = {-20, -160, 0};
  h.points[8] = {-20, -185, 0};  // extended: 0.90 palm lengths from the knuckle
  h.presence = 0.9f;
  hf::NodeRunner r("type: mp_index_fingertip\nparams: { min_extension: 0.5 }");
  r.set("landmarks", h);
  r.step();
  EXPECT_NE(r.get<hf::Fingertip>("tip"), nullptr) << "an extended index points";
  h.points[7] = {-20, -110, 0};
  h.points[8] = {-20, -125, 0};  // curled: 0.30 palm lengths
  r.set("landmarks", h);
  r.step();
  EXPECT_EQ(r.get<hf::Fingertip>("tip"), nullptr) << "a curled index is no pointing tip";
  hf::NodeRunner any("type: mp_index_fingertip");
  any.set("landmarks", h);
  any.step();
  EXPECT_NE(any.get<hf::Fingertip>("tip"), nullptr) << "min_extension 0: any pose";
}

TEST_F(MediapipePlugin, IndexFingertipIsLandmark8InsideTheRegion) {
  hf::HandLandmarks h;
  for (int i = 0; i < 21; ++i) h.points[i] = {10.0f * i, 5.0f * i, 0.0f};
  h.presence = 0.9f;
  hf::ScreenQuad q;
  q.corners = {cv::Point2f(50, 0), cv::Point2f(100, 0), cv::Point2f(100, 60), cv::Point2f(50, 60)};
  {
    hf::NodeRunner r("type: mp_index_fingertip");
    r.set("landmarks", h);
    r.step();
    const auto* t = r.get<hf::Fingertip>("tip");
    ASSERT_NE(t, nullptr);
    EXPECT_FLOAT_EQ(t->point.x, 80);
    EXPECT_FLOAT_EQ(t->point.y, 40);
    EXPECT_FLOAT_EQ(t->confidence, 0.9f);
    EXPECT_EQ(t->finger, 1);
  }
  hf::NodeRunner r("type: mp_index_fingertip\nparams: { require_region: true, min_presence: 0.5 }");
  r.set("landmarks", h);
  r.set("region", q);
  r.step();
  EXPECT_NE(r.get<hf::Fingertip>("tip"), nullptr);
  q.corners = {cv::Point2f(0, 0), cv::Point2f(50, 0), cv::Point2f(50, 60), cv::Point2f(0, 60)};
  r.set("landmarks", h);
  r.set("region", q);
  r.step();
  EXPECT_EQ(r.get<hf::Fingertip>("tip"), nullptr) << "tip (80, 40) outside the region";
  r.set("landmarks", h);
  r.set("region", hf::Packet::empty({}));
  r.step();
  EXPECT_EQ(r.get<hf::Fingertip>("tip"), nullptr) << "require_region without a region";
  h.presence = 0.4f;
  q.corners = {cv::Point2f(50, 0), cv::Point2f(100, 0), cv::Point2f(100, 60), cv::Point2f(50, 60)};
  r.set("landmarks", h);
  r.set("region", q);
  r.step();
  EXPECT_EQ(r.get<hf::Fingertip>("tip"), nullptr) << "presence below min_presence";
}

TEST_F(MediapipePlugin, FlushFrameWithoutAnImageIsNoError) {
  HANDFLOW_REQUIRE_MODEL(palm_model, "palm_detection_lite.tflite");
  // A graph with a flush_at_end node (swipe_detector) has one more frame at the end with empty
  // inputs; the model nodes, with no image to work on, are not called and emit nothing.
  hf::NodeRunner palm("type: mp_palm_detector");
  hf::NodeRunner hand("type: mp_hand_landmarks");
  EXPECT_NO_THROW(palm.step_flush());
  EXPECT_EQ(palm.get<PalmDetections>("palms"), nullptr);
  EXPECT_NO_THROW(hand.step_flush());
  EXPECT_EQ(hand.get<hf::HandLandmarks>("landmarks"), nullptr);
  // An empty image on an ordinary frame is still an error naming the input.
  EXPECT_THROW(palm.step(), std::exception);
}

// A constructed finger: DIP (landmark 7) at (100, 100), TIP (8) at (100, 80), pointing up.
hf::HandLandmarks upright_finger(float handedness) {
  hf::HandLandmarks h;
  for (int i = 0; i < 21; ++i) h.points[i] = {100.0f, 150.0f, 0.0f};
  h.points[7] = {100.0f, 100.0f, 0.0f};
  h.points[8] = {100.0f, 80.0f, 0.0f};
  h.presence = 0.9f;
  h.handedness = handedness;
  return h;
}

TEST_F(MediapipePlugin, IndexFingertipNodeAppliesTheAdapterBeforeTheRegionTest) {
  const hf::HandLandmarks h = upright_finger(0.1f);
  hf::NodeRunner r("type: mp_index_fingertip\nparams: { tip_along: -0.5, tip_across: 0.25 }");
  r.set("landmarks", h);
  r.step();
  const auto* t = r.get<hf::Fingertip>("tip");
  ASSERT_NE(t, nullptr);
  EXPECT_NEAR(t->point.x, 105.0f, 1e-4f);
  EXPECT_NEAR(t->point.y, 90.0f, 1e-4f);
  // Region y in [85, 120]: landmark 8 (y 80) is outside, the adapted tip (y 90) inside.
  hf::ScreenQuad q;
  q.corners = {cv::Point2f(50, 85), cv::Point2f(150, 85), cv::Point2f(150, 120),
               cv::Point2f(50, 120)};
  r.set("landmarks", h);
  r.set("region", q);
  r.step();
  EXPECT_NE(r.get<hf::Fingertip>("tip"), nullptr) << "the adapted tip lies inside the region";
  hf::NodeRunner raw("type: mp_index_fingertip");
  raw.set("landmarks", h);
  raw.set("region", q);
  raw.step();
  EXPECT_EQ(raw.get<hf::Fingertip>("tip"), nullptr) << "landmark 8 lies outside the region";
  // Out of range parameters are rejected.
  EXPECT_THROW(hf::NodeRunner("type: mp_index_fingertip\nparams: { tip_along: 1.5 }"),
               std::exception);
}

TEST_F(MediapipePlugin, RunsInAGraphLoadedThroughItsPluginsKey) {
  HANDFLOW_REQUIRE_MODEL(palm_model, "palm_detection_lite.tflite");
  hf::GraphConfig g = hf::parse_graph("graph: p\nplugins: [" + kPlugin + R"(]
nodes:
  - { id: src, type: test_source, params: { frames: 5, width: 64, height: 48 } }
  - { id: palm, type: mp_palm_detector, inputs: { image: src.image, skip: hand.landmarks@prev } }
  - { id: hand, type: mp_hand_landmarks, inputs: { image: src.image, palms: palm.palms } }
  - { id: tip, type: mp_index_fingertip, inputs: { landmarks: hand.landmarks } }
  - { id: sink, type: null_sink, inputs: { in: tip.tip } }
)",
                                      "p.yaml");
  for (const auto& p : g.plugins) hf::load_plugin(p);
  hf::Scheduler s(hf::validate(g, hf::Registry::global()), {});
  const hf::RunReport rep = s.run();
  EXPECT_TRUE(rep.error.empty()) << rep.error;
  EXPECT_EQ(rep.frames_total, 5u);
}

}  // namespace
}  // namespace handflow::mp
