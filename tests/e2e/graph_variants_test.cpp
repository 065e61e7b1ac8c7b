// Variant graphs that are meant to be copies of their base graph except for named nodes stay
// in sync with it: the same nodes, types, inputs and parameters everywhere else.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <set>
#include <string>

namespace {

const std::string kGraphs = std::string(HANDFLOW_SOURCE_DIR) + "/graphs/";

// id -> the node's YAML, as text (type, inputs, params), without the ids in `skip`.
std::map<std::string, std::string> nodes_of(const std::string& file,
                                            const std::set<std::string>& skip) {
  const YAML::Node g = YAML::LoadFile(kGraphs + file);
  std::map<std::string, std::string> out;
  for (const auto& n : g["nodes"]) {
    const std::string id = n["id"].as<std::string>();
    if (skip.count(id)) continue;
    YAML::Emitter e;
    e << n;
    out[id] = e.c_str();
  }
  return out;
}

void expect_same_apart_from(const std::string& base, const std::string& variant,
                            const std::set<std::string>& base_only,
                            const std::set<std::string>& variant_only) {
  const auto a = nodes_of(base, base_only), b = nodes_of(variant, variant_only);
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

}  // namespace
