#include "nodes/synth/realism.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <ostream>

#include "nodes/synth/sensors.hpp"

namespace hf::synth {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

RealismRow summarise(const std::string& source, const std::vector<SkinFractions>& f) {
  std::vector<double> h, b, l;
  for (const auto& x : f) {
    h.push_back(x.hand);
    b.push_back(x.background);
    l.push_back(x.background_large);
  }
  return {source, static_cast<int>(f.size()), {median(h), median(b), median(l)}};
}

std::filesystem::path data_dir(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("HANDFLOW_DATA")) return env;
  return "../shared/data";
}

// Frames spread over the sequences each sensor is meant for, with varying seeds.
template <class Sensor, class Config>
std::vector<SkinFractions> sample_sensor(const std::vector<std::string>& sequences,
                                         const RealismOptions& opt) {
  std::vector<SkinFractions> out;
  const int per = std::max(1, (opt.frames + static_cast<int>(sequences.size()) - 1) /
                                  static_cast<int>(sequences.size()));
  for (size_t i = 0; i < sequences.size() && static_cast<int>(out.size()) < opt.frames; ++i) {
    Config c;
    c.sequence = sequences[i];
    c.seed = opt.seed + static_cast<int64_t>(i);
    c.clutter = opt.clutter;
    const Sensor s(c);
    for (int k = 0; k < per && static_cast<int>(out.size()) < opt.frames; ++k) {
      const SensorFrame f = s.render(s.frames() * (2 * k + 1) / (2 * per));
      out.push_back(skin_fractions(f.color, f.mask));
    }
  }
  return out;
}

}  // namespace

cv::Mat skin_rule_mask(const cv::Mat& bgr) {
  cv::Mat ycrcb, mask;
  cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);
  cv::inRange(ycrcb, cv::Scalar(0, 133, 77), cv::Scalar(255, 173, 127), mask);
  return mask;
}

SkinFractions skin_fractions(const cv::Mat& bgr, const cv::Mat& mask) {
  const cv::Mat skin = skin_rule_mask(bgr);
  cv::Mat hand = mask > 0, bg = mask == 0;
  SkinFractions f;
  const double nh = cv::countNonZero(hand), nb = cv::countNonZero(bg);
  cv::Mat hs, bs;
  cv::bitwise_and(skin, hand, hs);
  cv::bitwise_and(skin, bg, bs);
  f.hand = nh > 0 ? cv::countNonZero(hs) / nh : 0;
  f.background = nb > 0 ? cv::countNonZero(bs) / nb : 0;
  // Large skin-like background regions, after removing speckle.
  cv::Mat opened, labels, stats, centroids;
  cv::morphologyEx(bs, opened, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
  const int n = cv::connectedComponentsWithStats(opened, labels, stats, centroids, 8, CV_32S);
  const double min_area = 0.01 * bgr.total();
  double large = 0;
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) >= min_area) large += stats.at<int>(i, cv::CC_STAT_AREA);
  f.background_large = nb > 0 ? large / nb : 0;
  return f;
}

std::vector<RealismRow> measure_realism(const RealismOptions& opt) {
  std::vector<RealismRow> rows;
  const std::filesystem::path dir = data_dir(opt.data_dir) / "hands" / "skin-masks";
  std::vector<SkinFractions> real;
  if (std::filesystem::is_directory(dir / "rgb")) {
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir / "rgb"))
      files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& p : files) {
      if (opt.max_real_images > 0 && static_cast<int>(real.size()) >= opt.max_real_images) break;
      const cv::Mat img = cv::imread(p.string(), cv::IMREAD_COLOR);
      const cv::Mat mask =
          cv::imread((dir / "mask" / p.stem()).string() + ".png", cv::IMREAD_GRAYSCALE);
      if (img.empty() || mask.empty() || img.size() != mask.size()) continue;
      real.push_back(skin_fractions(img, mask));
    }
  }
  rows.push_back(summarise("real: hands/skin-masks", real));
  rows.push_back(summarise(
      "synthetic_rgbd",
      sample_sensor<RgbdSensor, RgbdConfig>(
          {"occlusion_1", "lateral_bend", "palm_pose", "occlusion_3", "distractors"}, opt)));
  rows.push_back(summarise(
      "synthetic_stereo (left)",
      sample_sensor<StereoSensor, StereoConfig>({"palm_pose", "occlusion_2", "hover"}, opt)));
  rows.push_back(
      summarise("synthetic_egocentric", sample_sensor<EgocentricSensor, EgocentricConfig>(
                                            {"swipe_left", "gestures", "hover", "wander"}, opt)));
  return rows;
}

void print_realism(const std::vector<RealismRow>& rows, std::ostream& out) {
  out << "Skin rule 77<=Cb<=127, 133<=Cr<=173; medians over images\n";
  out << std::left << std::setw(28) << "source" << std::right << std::setw(8) << "images"
      << std::setw(12) << "hand in" << std::setw(12) << "bg in" << std::setw(16) << "bg in, large"
      << "\n";
  out << std::fixed << std::setprecision(1);
  for (const auto& r : rows) {
    out << std::left << std::setw(28) << r.source << std::right << std::setw(8) << r.images;
    if (r.images == 0) {
      out << "   (no images found)\n";
      continue;
    }
    out << std::setw(11) << 100 * r.median.hand << "%" << std::setw(11) << 100 * r.median.background
        << "%" << std::setw(15) << 100 * r.median.background_large << "%\n";
  }
}

}  // namespace hf::synth
