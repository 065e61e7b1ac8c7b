#include "nodes/synth/ground_truth.hpp"

namespace hf::synth {

namespace {

constexpr const char* kJointNames[4] = {"base", "middle", "top", "tip"};

nlohmann::json p2(const cv::Point2d& p) {
  return {p.x, p.y};
}
nlohmann::json p3(const cv::Point3d& p) {
  return {p.x, p.y, p.z};
}
cv::Point2d get2(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>()};
}
cv::Point3d get3(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}
bool has_joint(int finger, int joint) {
  return !(finger == 0 && joint == 2);
}

}  // namespace

void to_json(nlohmann::json& j, const GroundTruth& g) {
  j = {{"frame", g.frame},       {"time_s", g.time_s},         {"sensor", g.sensor},
       {"sequence", g.sequence}, {"repetition", g.repetition}, {"hand_present", g.hand_present}};
  if (g.egocentric) {
    nlohmann::json s = nlohmann::json::array(), b = nlohmann::json::array();
    for (int i = 0; i < 4; ++i) {
      s.push_back(p2(g.screen_corners[i]));
      b.push_back(p2(g.bezel_corners[i]));
    }
    j["screen_corners"] = s;
    j["bezel_corners"] = b;
    j["screen_visible"] = g.screen_visible;
    j["display"] = g.display;
    j["gesture"] = g.gesture;
    j["gesture_index"] = g.gesture_index;
  }
  if (!g.hand_present) return;
  j["palm_center3d"] = p3(g.palm_center3d);
  j["palm_center_model"] = p3(g.palm_center_model);
  j["palm_center2d"] = p2(g.palm_center2d);
  if (g.stereo) j["palm_center2d_right"] = p2(g.palm_center2d_right);
  nlohmann::json fingers = nlohmann::json::object();
  for (int f = 0; f < kFingers; ++f) {
    const FingerTruth& ft = g.fingers[f];
    nlohmann::json jf = {{"visible", ft.visible},
                         {"visible_pixels", ft.visible_pixels},
                         {"scripted_visible", ((g.scripted_visible >> f) & 1u) != 0}};
    nlohmann::json j3 = nlohmann::json::object(), j2 = nlohmann::json::object(),
                   jr = nlohmann::json::object();
    for (int k = 0; k < 4; ++k) {
      if (!has_joint(f, k)) continue;
      j3[kJointNames[k]] = p3(ft.joints3d[k]);
      j2[kJointNames[k]] = p2(ft.joints2d[k]);
      jr[kJointNames[k]] = p2(ft.joints2d_right[k]);
    }
    jf["joints3d"] = j3;
    jf["joints2d"] = j2;
    if (g.stereo) jf["joints2d_right"] = jr;
    fingers[kFingerNames[f]] = jf;
  }
  j["fingers"] = fingers;
  j["angles"] = g.angles;
  j["pose"] = g.pose;
  j["hand_scale"] = g.hand_scale;
  j["holding"] = g.holding;
  j["hand_pixels"] = g.hand_pixels;
}

void from_json(const nlohmann::json& j, GroundTruth& g) {
  g = GroundTruth{};
  g.frame = j.value("frame", int64_t{0});
  g.time_s = j.value("time_s", 0.0);
  g.sensor = j.value("sensor", std::string());
  g.sequence = j.value("sequence", std::string());
  g.repetition = j.value("repetition", 0);
  g.hand_present = j.value("hand_present", false);
  if (j.contains("screen_corners")) {
    g.egocentric = true;
    for (int i = 0; i < 4; ++i) {
      g.screen_corners[i] = get2(j.at("screen_corners").at(i));
      g.bezel_corners[i] = get2(j.at("bezel_corners").at(i));
    }
    // Datasets rendered before display styles had only a lit laptop.
    g.screen_visible = j.value("screen_visible", true);
    g.display = j.value("display", std::string("laptop"));
    g.gesture = j.value("gesture", std::string("none"));
    g.gesture_index = j.value("gesture_index", -1);
  }
  if (!g.hand_present) return;
  g.palm_center3d = get3(j.at("palm_center3d"));
  g.palm_center_model = get3(j.at("palm_center_model"));
  g.palm_center2d = get2(j.at("palm_center2d"));
  g.stereo = j.contains("palm_center2d_right");
  if (g.stereo) g.palm_center2d_right = get2(j.at("palm_center2d_right"));
  g.scripted_visible = 0;
  for (int f = 0; f < kFingers; ++f) {
    const auto& jf = j.at("fingers").at(kFingerNames[f]);
    FingerTruth& ft = g.fingers[f];
    ft.visible = jf.value("visible", false);
    ft.visible_pixels = jf.value("visible_pixels", 0);
    if (jf.value("scripted_visible", false)) g.scripted_visible |= 1u << f;
    for (int k = 0; k < 4; ++k) {
      const int src = has_joint(f, k) ? k : 1;  // the thumb's missing top joint repeats its IP
      ft.joints3d[k] = get3(jf.at("joints3d").at(kJointNames[src]));
      ft.joints2d[k] = get2(jf.at("joints2d").at(kJointNames[src]));
      if (g.stereo) ft.joints2d_right[k] = get2(jf.at("joints2d_right").at(kJointNames[src]));
    }
  }
  g.angles = j.at("angles").get<HandAngles>();
  g.pose = j.at("pose").get<HandPose>();
  g.hand_scale = j.value("hand_scale", 1.0);
  g.holding = j.value("holding", false);
  g.hand_pixels = j.value("hand_pixels", 0);
}

}  // namespace hf::synth
