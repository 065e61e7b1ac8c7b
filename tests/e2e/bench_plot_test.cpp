// `handflow bench --plot FILE.svg --json FILE`: the JSON carries each node's latency histogram
// (bins that hold every timed call) and the SVG draws one histogram per node.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "tests/e2e/cli_support.hpp"

namespace {

TEST(BenchPlot, HistogramBinsInTheJsonAndOnePanelPerNodeInTheSvg) {
  const auto dir = hf::e2e::fresh_test_dir("handflow-bench-plot");
  const std::string graph = std::string(HANDFLOW_SOURCE_DIR) + "/graphs/synthetic_preview.yaml";
  const auto svg = dir / "plots" / "latency.svg", json = dir / "bench.json";
  const hf::e2e::Result r =
      hf::e2e::run("bench " + graph + " --frames 20 --warmup 2 --out " + (dir / "out").string() +
                   " --plot " + svg.string() + " --json " + json.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(hf::e2e::read_text(json));
  const std::string text = hf::e2e::read_text(svg);
  ASSERT_EQ(text.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u) << text.substr(0, 80);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
  for (const auto& n : j["nodes"]) {
    uint64_t in_bins = 0;
    double last_hi = 0;
    for (const auto& b : n["histogram"]) {
      EXPECT_LT(b["lo_us"].get<double>(), b["hi_us"].get<double>());
      EXPECT_GE(b["lo_us"].get<double>(), last_hi) << "bins overlap or are out of order";
      last_hi = b["hi_us"];
      EXPECT_GT(b["count"].get<uint64_t>(), 0u);
      in_bins += b["count"].get<uint64_t>();
    }
    EXPECT_EQ(in_bins, n["timed_calls"].get<uint64_t>()) << n["id"];
    // The p50 lies in the bins' range.
    if (in_bins) {
      EXPECT_GE(n["p50_us"].get<double>(), n["histogram"][0]["lo_us"].get<double>()) << n["id"];
      EXPECT_LE(n["p50_us"].get<double>(), last_hi) << n["id"];
    }
    const std::string id = n["id"];
    EXPECT_NE(text.find(">" + id + "</text>"), std::string::npos) << id;
  }
  // One bar per bin of every node.
  size_t bins = 0;
  for (const auto& n : j["nodes"]) bins += n["histogram"].size();
  const std::regex bar("<rect x=");
  EXPECT_EQ(static_cast<size_t>(std::distance(std::sregex_iterator(text.begin(), text.end(), bar),
                                              std::sregex_iterator())),
            bins);
  std::filesystem::remove_all(dir);
}

}  // namespace
