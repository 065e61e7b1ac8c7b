// Variant graphs that are meant to be copies of their base graph except for named nodes stay
// in sync with it: the same nodes, types, inputs and parameters everywhere else.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <set>
#include <string>

namespace {

const std::string kGraphs = std::string(HANDFLOW_SOURCE_DIR) + "/graphs/";

// id -> the node's YAML, as text (type, inputs, params), without the ids in `skip` and without
// the parameters named in `unset` (e.g. a file path the variant reads from elsewhere).
std::map<std::string, std::string> nodes_of(const std::string& file,
                                            const std::set<std::string>& skip,
                                            const std::set<std::string>& unset = {}) {
  const YAML::Node g = YAML::LoadFile(kGraphs + file);
  std::map<std::string, std::string> out;
  for (const auto& n : g["nodes"]) {
    const std::string id = n["id"].as<std::string>();
    if (skip.count(id)) continue;
    YAML::Node copy = YAML::Clone(n);
    if (copy["params"])
      for (const auto& k : unset) copy["params"].remove(k);
    YAML::Emitter e;
    e << copy;
    out[id] = e.c_str();
  }
  return out;
}

void expect_same_apart_from(const std::string& base, const std::string& variant,
                            const std::set<std::string>& base_only,
                            const std::set<std::string>& variant_only,
                            const std::set<std::string>& unset = {}) {
  const auto a = nodes_of(base, base_only, unset), b = nodes_of(variant, variant_only, unset);
  EXPECT_EQ(a.size(), b.size()) << base << " vs " << variant;
  for (const auto& [id, text] : a) {
    auto it = b.find(id);
    ASSERT_NE(it, b.end()) << variant << " lacks node '" << id << "' of " << base;
    EXPECT_EQ(text, it->second) << "node '" << id << "' differs between " << base << " and "
                                << variant;
  }
  // The nodes the variant replaces are really there (the test would pass vacuously otherwise).
  const auto all_a = nodes_of(base, {}), all_b = nodes_of(variant, {});
  for (const auto& id : base_only) EXPECT_TRUE(all_a.count(id)) << base << ": no '" << id << "'";
  for (const auto& id : variant_only)
    EXPECT_TRUE(all_b.count(id)) << variant << ": no '" << id << "'";
}

TEST(GraphVariants, TrueScreenIsTheSwipeGraphWithTheScreenFromTheTruth) {
  expect_same_apart_from("egocentric_swipe.yaml", "egocentric_swipe.true_screen.yaml",
                         {"grey", "segments", "refined"}, {"refined"});
}

TEST(GraphVariants, SeedChainDiffersOnlyInTheScreenChainAndTheTipTrack) {
  // The seed chain variant keeps the graph as it was before display_quad: the screen chain and
  // the fingertip smoothing of that time.
  expect_same_apart_from("egocentric_swipe.yaml", "egocentric_swipe.seed_chain.yaml",
                         {"grey", "segments", "refined", "tracked", "tip", "swipe"},
                         {"edges", "hough", "oriented", "extended", "crossings", "corners",
                          "refined", "tip", "swipe"});
}

TEST(GraphVariants, LiveIsTheRealVideoGraphOnTheCameraStream) {
  expect_same_apart_from("egocentric_swipe_real_video.yaml", "egocentric_swipe.live.yaml",
                         {"camera"}, {"camera"});
}

// The Kinect graph is the main graph on kinect_source (plugins/freenect) instead of synthetic_rgbd.
TEST(GraphVariants, KinectIsTheLackGraphOnAKinect) {
  expect_same_apart_from("lack2014_hand_pose.yaml", "lack2014_hand_pose.kinect.yaml", {"camera"},
                         {"camera"});
  // Live, so not scored by the base graph's evaluation: a name of its own and no `evaluation`.
  const YAML::Node kinect = YAML::LoadFile(kGraphs + "lack2014_hand_pose.kinect.yaml");
  EXPECT_EQ(kinect["graph"].as<std::string>(), "lack2014_hand_pose_kinect");
  EXPECT_FALSE(kinect["evaluation"]);
}

// The headless graph is the main graph without its render and writers (same evaluator: same
// graph name), so what `handflow eval` measures on it is what the main graph computes.
TEST(GraphVariants, HeadlessIsTheLackGraphWithoutRenderAndWriters) {
  expect_same_apart_from("lack2014_hand_pose.yaml", "lack2014_hand_pose.headless.yaml",
                         {"simulation", "overlay", "video", "frames", "log"}, {});
  // Scored by the base graph's evaluation.
  EXPECT_EQ(
      YAML::LoadFile(kGraphs + "lack2014_hand_pose.yaml")["graph"].as<std::string>(),
      YAML::LoadFile(kGraphs + "lack2014_hand_pose.headless.yaml")["evaluation"].as<std::string>());
}

// "The processing nodes and their parameters are those of graphs/ng2014_stereo_ar.yaml": only the
// camera, the calibration file (the recording's own rig) and the writers differ.
TEST(GraphVariants, StereoDatasetIsTheStereoGraphOnRecordedPairs) {
  expect_same_apart_from("ng2014_stereo_ar.yaml", "ng2014_stereo_ar.dataset.yaml",
                         {"camera", "video", "pose_log"}, {"camera"}, {"calibration"});
}

// "Everything else is that graph's": only the left view's segmentation differs (the true
// silhouette instead of the skin mask, and the contour reading it).
TEST(GraphVariants, TrueSilhouetteIsTheStereoGraphWithTheTrueLeftMask) {
  expect_same_apart_from("ng2014_stereo_ar.yaml", "ng2014_stereo_ar.true_silhouette.yaml",
                         {"skin_left", "contour_left"}, {"mask_left", "contour_left"});
  const auto a = nodes_of("ng2014_stereo_ar.yaml", {}),
             b = nodes_of("ng2014_stereo_ar.true_silhouette.yaml", {});
  std::string base = a.at("contour_left"), variant = b.at("contour_left");
  base.replace(base.find("skin_left.mask"), 14, "mask_left.image");
  EXPECT_EQ(base, variant) << "contour_left differs in more than its mask";
}

// The seed-chain screen frames graph: the real-frame graph with the seed's screen chain.
TEST(GraphVariants, ScreenFramesSeedChainDiffersOnlyInTheScreenChain) {
  expect_same_apart_from(
      "egocentric_swipe_screen_frames.yaml", "egocentric_swipe_screen_frames.seed_chain.yaml",
      {"grey", "segments", "screen"},
      {"edges", "hough", "oriented", "extended", "crossings", "corners", "screen"});
}

// The MediaPipe graphs replace the classical fingertip chain and keep the rest. The synthetic one
// was made from the graph when it still had the seed's screen chain, and kept it (it is not the
// current egocentric_swipe.yaml); its camera also lacks the base's `wallpaper: bright`. Both are
// left as they are (changing them changes its evaluation); this pins everything else.
TEST(GraphVariants, MediapipeGraphsDifferOnlyInTheFingertipChain) {
  expect_same_apart_from("egocentric_swipe.seed_chain.yaml", "egocentric_swipe.mediapipe.yaml",
                         {"camera", "skin", "inroi", "hand", "tip_raw"},
                         {"camera", "palm", "hand", "tip_raw"});
  // swipe.max_step is the skin chain's guard against the tip jumping between skin blobs.
  expect_same_apart_from("egocentric_swipe_real.yaml", "egocentric_swipe.mediapipe_real.yaml",
                         {"skin", "hand", "tip_raw", "swipe"},
                         {"palm", "hand", "tip_raw", "swipe"});
  const auto a = nodes_of("egocentric_swipe.seed_chain.yaml", {}, {"wallpaper"}),
             b = nodes_of("egocentric_swipe.mediapipe.yaml", {});
  EXPECT_EQ(a.at("camera"), b.at("camera")) << "the cameras differ in more than the wallpaper";
}

}  // namespace
