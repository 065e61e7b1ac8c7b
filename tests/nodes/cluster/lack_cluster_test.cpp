#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "core/node_runner.hpp"
#include "nodes/cluster/dbscan.hpp"
#include "nodes/hand/lack_fingertips.hpp"
#include "tests/nodes/hand/drawn_hand.hpp"

namespace hf::lack {
namespace {

// Algorithms 1-3 exactly as printed, with the O(n^2) region query of the thesis.
std::vector<int> brute_dbscan(const std::vector<cv::Point2f>& pts, double eps, int min_pts) {
  const int n = static_cast<int>(pts.size());
  std::vector<int> label(n, kNoise);
  std::vector<char> visited(n, 0);
  const auto query = [&](int i) {
    std::vector<int> out;
    for (int j = 0; j < n; ++j)
      if (cv::norm(pts[j] - pts[i]) <= eps) out.push_back(j);
    return out;
  };
  int c = 0;
  for (int p = 0; p < n; ++p) {
    if (visited[p]) continue;
    visited[p] = 1;
    std::vector<int> nb = query(p);
    if (static_cast<int>(nb.size()) < min_pts) continue;
    label[p] = c;
    for (size_t k = 0; k < nb.size(); ++k) {
      const int q = nb[k];
      if (!visited[q]) {
        visited[q] = 1;
        const std::vector<int> nb2 = query(q);
        if (static_cast<int>(nb2.size()) >= min_pts) nb.insert(nb.end(), nb2.begin(), nb2.end());
      }
      if (label[q] == kNoise) label[q] = c;
    }
    ++c;
  }
  return label;
}

std::vector<cv::Point2f> blobs(int per_blob, int noise, uint64_t seed) {
  cv::RNG rng(seed);
  std::vector<cv::Point2f> pts;
  const cv::Point2f centre[3] = {{20, 20}, {80, 30}, {50, 90}};
  for (const auto& c : centre)
    for (int i = 0; i < per_blob; ++i)
      pts.emplace_back(c.x + static_cast<float>(rng.gaussian(3)),
                       c.y + static_cast<float>(rng.gaussian(3)));
  for (int i = 0; i < noise; ++i)
    pts.emplace_back(rng.uniform(-200.f, 300.f), rng.uniform(150.f, 400.f));
  return pts;
}

TEST(Dbscan, MatchesTheBruteForceReference) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    const auto pts = blobs(150, 40, seed);
    for (double eps : {1.0, 2.0, 4.0})
      for (int min_pts : {3, 6})
        EXPECT_EQ(dbscan(pts, eps, min_pts), brute_dbscan(pts, eps, min_pts))
            << "seed " << seed << " eps " << eps << " min_pts " << min_pts;
  }
}

TEST(Dbscan, FindsTheKnownClustersAndNoise) {
  const auto pts = blobs(200, 30, 7);
  const std::vector<int> l = dbscan(pts, 3.0, 5);
  for (int b = 0; b < 3; ++b) {
    std::map<int, int> count;
    for (int i = b * 200; i < (b + 1) * 200; ++i) ++count[l[i]];
    const auto best = std::max_element(count.begin(), count.end(),
                                       [](auto& x, auto& y) { return x.second < y.second; });
    EXPECT_NE(best->first, kNoise);
    EXPECT_GE(best->second, 190) << "blob " << b;
  }
  std::set<int> blob_labels(l.begin(), l.begin() + 600);
  blob_labels.erase(kNoise);
  EXPECT_EQ(blob_labels.size(), 3u);
  int noise = 0;
  for (int i = 600; i < 630; ++i) noise += l[i] == kNoise;
  EXPECT_EQ(noise, 30) << "the sparse points are noise";
  EXPECT_TRUE(dbscan({}, 2.0, 3).empty());
}

// The lattice version (used on mask pixels) against the grid version and the brute force, on
// random blob masks sampled with several strides, in raster and in shuffled order.
TEST(Dbscan, LatticeQueryGivesTheSameLabels) {
  cv::RNG rng(11);
  for (int trial = 0; trial < 6; ++trial) {
    cv::Mat m = cv::Mat::zeros(90, 120, CV_8UC1);
    for (int b = 0; b < 8; ++b)
      cv::circle(m, cv::Point(rng.uniform(0, 120), rng.uniform(0, 90)), rng.uniform(2, 12),
                 cv::Scalar(255), cv::FILLED);
    for (int k = 0; k < 150; ++k) m.at<uint8_t>(rng.uniform(0, 90), rng.uniform(0, 120)) = 255;
    for (int stride : {1, 2, 3}) {
      std::vector<cv::Point> pts;
      for (int y = 1; y < m.rows; y += stride)
        for (int x = 2; x < m.cols; x += stride)
          if (m.at<uint8_t>(y, x)) pts.emplace_back(x, y);
      if (trial % 2) cv::randShuffle(pts, 1.0, &rng);
      std::vector<cv::Point2f> fpts(pts.begin(), pts.end());
      for (double eps : {1.0, 1.5, 2.5, 4.0})
        for (int min_pts : {1, 4, 9}) {
          const std::vector<int> want = dbscan(fpts, eps * stride, min_pts);
          EXPECT_EQ(dbscan_lattice(pts, stride, eps * stride, min_pts), want)
              << "trial " << trial << " stride " << stride << " eps " << eps << " min_pts "
              << min_pts;
          if (trial == 0 && stride == 2) {
            EXPECT_EQ(brute_dbscan(fpts, eps * stride, min_pts), want);
          }
        }
    }
  }
  EXPECT_TRUE(dbscan_lattice({}, 1, 2.0, 3).empty());
  EXPECT_THROW(dbscan_lattice({{0, 0}, {3, 0}}, 2, 2.0, 3), std::invalid_argument);
  EXPECT_THROW(dbscan_lattice({{0, 0}, {0, 0}}, 1, 2.0, 3), std::invalid_argument);
}

TEST(Dbscan, GridIndexIsNotQuadratic) {
  // 40000 pixels of a dense 200x200 square: the brute force would need 1.6e9 distance checks.
  std::vector<cv::Point2f> pts;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) pts.emplace_back(static_cast<float>(x), static_cast<float>(y));
  // Counted, not timed: each query reads the 3x3 cells of 1.5 px around its point, about
  // 9 x 2.25 = 20 points, so at most a few dozen distances per point (the scan: 40000 each).
  uint64_t checks = 0;
  const std::vector<int> l = dbscan(pts, 1.5, 4, &checks);
  EXPECT_EQ(std::set<int>(l.begin(), l.end()).size(), 1u);
  EXPECT_GE(checks, 9 * pts.size()) << "every point's own neighbourhood is read";
  EXPECT_LE(checks, 40 * pts.size());
  EXPECT_EQ(dbscan(pts, 1.5, 4), l) << "counting changes nothing";
}

TEST(LackFingerClusters, OneClusterPerFingerWithItsTip) {
  const test::DrawnHand h = test::draw_hand();
  const HandSegment seg = test::segment_of(h);
  const PalmCircle palm = test::palm_of(h);
  FingertipSet tips;
  tips.tips = find_fingertips(seg, palm, FingertipsParams{});
  tips.depth_mm.assign(tips.tips.size(), 700);
  ASSERT_EQ(tips.tips.size(), 5u);
  NodeRunner r("type: lack_finger_clusters\nparams: { eps: 2.5, min_pts: 4 }");
  r.set("segment", seg);
  r.set("palm", palm);
  r.set("tips", tips);
  r.step();
  const FingerClusters* c = r.get<FingerClusters>("clusters");
  ASSERT_NE(c, nullptr);
  ASSERT_EQ(c->clusters.size(), 5u) << "the forearm has no tip and is dropped";
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(c->clusters[i].tip, tips.tips[i]);
    // Every member is outside the cut disc and on the mask.
    for (const cv::Point& q : c->clusters[i].points) {
      EXPECT_GT(cv::norm(cv::Point2f(q) - h.palm), h.palm_radius * 1.15 - 0.5);
      ASSERT_EQ(h.mask.at<uint8_t>(q), 255);
    }
    EXPECT_GT(c->clusters[i].points.size(), 100u);
  }
  // Without tips there are no fingers; without inputs, nothing.
  r.set("segment", seg);
  r.set("palm", palm);
  r.set("tips", FingertipSet{});
  r.step();
  EXPECT_TRUE(r.get<FingerClusters>("clusters")->clusters.empty());
  r.step();
  EXPECT_TRUE(r.output("clusters").empty());
}

// Two fingers pressed together: one DBSCAN cluster with two tips, shared out by angle.
TEST(LackFingerClusters, FingersPressedTogetherAreSplitByAngle) {
  const PalmCircle palm{{200, 200}, 30, 700};
  HandSegment seg;
  seg.mask = cv::Mat::zeros(400, 400, CV_8UC1);
  std::vector<cv::Point> wedge;
  const double kDeg = CV_PI / 180;
  for (double a = -105; a <= -75; a += 1)
    wedge.emplace_back(cvRound(200 + 85 * std::cos(a * kDeg)),
                       cvRound(200 + 85 * std::sin(a * kDeg)));
  for (double a = -75; a >= -105; a -= 1)
    wedge.emplace_back(cvRound(200 + 36 * std::cos(a * kDeg)),
                       cvRound(200 + 36 * std::sin(a * kDeg)));
  cv::fillPoly(seg.mask, std::vector<std::vector<cv::Point>>{wedge}, 255);
  FingertipSet tips;
  const double tip_deg[2] = {-100, -80};
  for (double a : tip_deg)
    tips.tips.emplace_back(static_cast<float>(200 + 84 * std::cos(a * kDeg)),
                           static_cast<float>(200 + 84 * std::sin(a * kDeg)));
  tips.depth_mm = {700, 690};
  const auto run = [&](const std::string& params) {
    NodeRunner r("type: lack_finger_clusters\nparams: " + params);
    r.set("segment", seg);
    r.set("palm", palm);
    r.set("tips", tips);
    r.step();
    return *r.get<FingerClusters>("clusters");
  };
  const FingerClusters split = run("{ eps: 2.5, min_pts: 4 }");
  ASSERT_EQ(split.clusters.size(), 2u);
  const int total = cv::countNonZero(seg.mask);
  size_t members = 0;
  for (int i = 0; i < 2; ++i) {
    const FingerCluster& c = split.clusters[i];
    EXPECT_EQ(c.tip, tips.tips[i]);
    EXPECT_EQ(c.tip_depth_mm, tips.depth_mm[i]);
    members += c.points.size();
    // Each pixel is on its tip's side of the wedge's bisector (-90 degrees).
    for (const cv::Point& q : c.points) {
      const double a = std::atan2(q.y - 200.0, q.x - 200.0) / kDeg;
      ASSERT_TRUE(i == 0 ? a <= -90 : a >= -90) << a;
    }
    // The halves are equal up to the bisector's own pixels.
    EXPECT_NEAR(static_cast<double>(c.points.size()), total / 2.0, total * 0.05);
  }
  EXPECT_GT(members, static_cast<size_t>(total * 0.95)) << "pixels inside the cut disc aside";
  const FingerClusters whole = run("{ eps: 2.5, min_pts: 4, split_merged: false }");
  ASSERT_EQ(whole.clusters.size(), 1u);
  EXPECT_EQ(whole.clusters[0].tip, tips.tips[0]) << "the tip furthest from the palm";
  EXPECT_EQ(whole.clusters[0].points.size(), members);
}

}  // namespace
}  // namespace hf::lack
