// Image formats on ports: a source's 16-bit depth wired into a node that takes 8-bit colour is
// refused by `validate` at the edge (file:line:col), also through a pass-through node, before a
// frame runs; formats that agree pass; the catalogue shows them.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/e2e/cli_support.hpp"

namespace {

using hf::e2e::Result;
using hf::e2e::run;

std::string graph_file(const std::filesystem::path& dir, const std::string& name,
                       const std::string& yaml) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << yaml;
  return (dir / name).string();
}

// synthetic_rgbd -> [identity] -> skin_mask, from the output `port`.
std::string skin_graph(const std::string& port, bool through_identity) {
  std::string y =
      "graph: formats\nnodes:\n  - id: camera\n    type: synthetic_rgbd\n"
      "    params: { frames: 2 }\n";
  std::string from = "camera." + port;
  if (through_identity) {
    y += "  - id: pass\n    type: identity\n    inputs: { in: " + from + " }\n";
    from = "pass.out";
  }
  y += "  - id: skin\n    type: skin_mask\n    inputs: { image: " + from + " }\n" +
       "  - id: log\n    type: jsonl_writer\n    inputs: { in: skin.mask }\n";
  return y;
}

TEST(ImageFormats, A16BitDepthIntoAColourInputIsRefusedAtTheEdge) {
  const auto dir = hf::e2e::fresh_test_dir("handflow-formats");
  Result r = run("validate " + graph_file(dir, "depth.yaml", skin_graph("depth", false)));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("depth.yaml:8:22: image format mismatch: input 'image' of node 'skin' "
                       "(skin_mask) accepts 8UC3, 8UC1, but 'camera.depth' gives 16UC1"),
            std::string::npos)
      << r.out;
  // The run refuses it the same way, before anything is written.
  r = run("run " + (dir / "depth.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "output.jsonl"));
  // Through a pass-through node the format is still known.
  r = run("validate " + graph_file(dir, "pass.yaml", skin_graph("depth", true)));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("but 'pass.out' gives 16UC1"), std::string::npos) << r.out;
  // Colour passes, directly and through identity.
  EXPECT_EQ(run("validate " + graph_file(dir, "color.yaml", skin_graph("color", false))).code, 0);
  EXPECT_EQ(run("validate " + graph_file(dir, "color2.yaml", skin_graph("color", true))).code, 0);
  std::filesystem::remove_all(dir);
}

TEST(ImageFormats, TheCatalogueShowsThem) {
  Result r = run("nodes skin_mask");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("image : Mat[8UC3|8UC1]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mask : Mat[8UC1]"), std::string::npos) << r.out;
  r = run("nodes --json");
  ASSERT_EQ(r.code, 0);
  bool found = false;
  for (const auto& n : nlohmann::json::parse(r.out))
    if (n["name"] == "synthetic_rgbd")
      for (const auto& o : n["outputs"])
        if (o["name"] == "depth") found = o["formats"] == nlohmann::json::array({"16UC1"});
  EXPECT_TRUE(found);
}

}  // namespace
