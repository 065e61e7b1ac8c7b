// lack_finger_numbering on input like the real SR305 recordings (issue 24): frames far apart in
// media time (every 20th frame kept), the hand turning by tens of degrees between two of them, and
// the forearm's end among five observations.
#include <gtest/gtest.h>

#include <cmath>

#include "core/node_runner.hpp"
#include "nodes/joints/lack_finger_numbering.hpp"

namespace hf::lack {
namespace {

constexpr double kDeg = CV_PI / 180;
const PalmCircle kPalm{{300, 240}, 35, 600};
// A right hand, palm to the camera, fingers up: the thumb on the image's right.
const double kAngle[5] = {-20, -60, -88, -112, -140};

// Finger `k` (5 = the forearm, opposite the fingers) with the hand turned by `turn` degrees.
FingerObservation at(int k, double turn) {
  const double a = ((k < 5 ? kAngle[k] : 100) + turn) * kDeg;
  const cv::Point2f d(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)));
  FingerObservation o;
  o.joint = kPalm.center + d * 35.f;
  o.centroid = kPalm.center + d * 60.f;
  o.tip = kPalm.center + d * 90.f;
  o.axis = d;
  o.tip_depth_mm = 600;
  const cv::Point2f n(-d.y, d.x);
  o.outline = {kPalm.center + d * 40.f + n * 5.f, kPalm.center + d * 85.f + n * 5.f,
               kPalm.center + d * 85.f - n * 5.f, kPalm.center + d * 40.f - n * 5.f};
  return o;
}

BaseJoints hand(std::initializer_list<int> ks, double turn) {
  BaseJoints b;
  for (int k : ks) b.fingers.push_back(at(k, turn));
  return b;
}

// "k" for each finger reported with number k on its own tip, "k?j" on finger j's, "k?x" on none.
std::string numbers(const NumberedFingers& f, double turn) {
  std::string s;
  for (int k = 0; k < 5; ++k) {
    if (!f.finger[k].visible) continue;
    int who = -1;
    for (int j = 0; j < 6; ++j)
      if (cv::norm(f.finger[k].tip - at(j, turn).tip) < 1) who = j;
    s += static_cast<char>('0' + k);
    if (who != k) s += '?', s += who < 0 ? 'x' : static_cast<char>('0' + who);
  }
  return s;
}

struct Numbering {
  explicit Numbering(const std::string& yaml = "type: lack_finger_numbering") : r(yaml) {}
  NodeRunner r;
  double t = 0;
  // One frame `frames` frames (at 30 fps) after the previous one.
  std::string step(const BaseJoints& b, double turn, int frames = 20) {
    t += frames / 30.0;
    r.set_media_time(t);
    r.set("joints", b);
    r.set("palm", kPalm);
    r.step();
    return numbers(r.output("fingers").get<NumberedFingers>(), turn);
  }
  bool initialised() const { return r.output("fingers").get<NumberedFingers>().initialised; }
};

TEST(LackFingerNumberingMotion, FiveWithTheForearmAmongThemAreNoInitialisation) {
  Numbering run;
  // Thumb, index, middle, ring and the forearm (little hidden): a hand's five joints lie on one
  // side of the palm, these span 240 degrees (the widest gap 120).
  EXPECT_EQ(run.step(hand({0, 1, 2, 3, 5}, 0), 0), "");
  EXPECT_FALSE(run.initialised());
  EXPECT_EQ(run.step(hand({0, 1, 2, 3, 4}, 0), 0), "01234");
  // The forearm beside four fingers once the wrist is known: not a finger, not a fifth.
  EXPECT_EQ(run.step(hand({0, 1, 2, 3, 5}, 0), 0), "0123");
  // The same with min_wrist_gap_deg at its old 90: the forearm is taken for a finger at once.
  Numbering old("type: lack_finger_numbering\nparams: { min_wrist_gap_deg: 90 }");
  EXPECT_NE(old.step(hand({0, 1, 2, 3, 5}, 0), 0), "");
}

TEST(LackFingerNumberingMotion, AHandTurnedFarBetweenTwoFramesKeepsItsNumbers) {
  Numbering run;
  EXPECT_EQ(run.step(hand({0, 1, 2, 3, 4}, 0), 0), "01234");
  // 20 frames later the hand has turned by 80 degrees: the little finger's centroid lands on the
  // index's old one (a centroid match that turns the wrist by 0), and the unturned wrist sector
  // would hold the thumb. The five lie on the joint map turned by 80: numbered again at once.
  EXPECT_EQ(run.step(hand({0, 1, 2, 3, 4}, 80), 80), "01234");
  // Turned back by 70 degrees with the little finger folded: the four keep their numbers, laid
  // onto the joint map by their best fit, not by the centroids.
  EXPECT_EQ(run.step(hand({0, 1, 2, 3}, 10), 10), "0123");
  EXPECT_EQ(run.step(hand({1, 2, 3}, 12), 12), "123");
}

TEST(LackFingerNumberingMotion, SettlingCountsTheFramesBetweenTwoCalls) {
  // Three fingers reappear beside the thumb: with frames 20 apart they have been out for 20
  // frames by the next one, more than settle_frames (8), and are shown then ...
  Numbering sparse;
  sparse.step(hand({0, 1, 2, 3, 4}, 0), 0);
  EXPECT_EQ(sparse.step(hand({0}, 0), 0), "0");
  EXPECT_EQ(sparse.step(hand({0, 1, 2, 3}, 0), 0), "0");
  EXPECT_EQ(sparse.step(hand({0, 1, 2, 3}, 0), 0), "0123");
  // ... at 30 fps only after settle_frames - 1 frames without a number.
  Numbering dense;
  dense.step(hand({0, 1, 2, 3, 4}, 0), 0, 1);
  dense.step(hand({0}, 0), 0, 1);
  int hidden = 0;
  while (dense.step(hand({0, 1, 2, 3}, 0), 0, 1) == "0" && hidden < 20) ++hidden;
  EXPECT_EQ(hidden, 7);
}

}  // namespace
}  // namespace hf::lack
