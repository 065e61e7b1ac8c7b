#include "nodes/calib/chessboard_source.hpp"

#include <algorithm>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"

namespace hf::nodes {

NodeSpec ChessboardSource::spec() {
  return SpecBuilder<ChessboardSource>("chessboard_source", "calib")
      .summary(
          "Chessboard views for calibration, mono or stereo pairs, from an OpenCV image list "
          "(stereo_calib.xml) or two glob patterns.")
      .reference("Ng, Tan, Wong, Sec. III-A (offline stereo calibration)")
      .output<cv::Mat>("left", "8UC3 left (or only) view", {"8UC3"})
      .output<cv::Mat>("right", "8UC3 right view; empty in mono", {"8UC3"})
      .output<std::string>("name", "the file names, \"left|right\"")
      .path(&Params::list, "list",
            "OpenCV image list (imagelist: left, right, ...); \"\" = use the globs",
            PathRole::input)
      .param(&Params::left_glob, "left_glob", "glob of the left (or mono) images, sorted")
      .param(&Params::right_glob, "right_glob", "glob of the right images (\"\" = mono)")
      .param(&Params::mono, "mono", "one camera: every list entry is a view")
      .example(
          "- id: boards\n  type: chessboard_source\n  params: { list: "
          "../shared/data/opencv-samples/stereo_calib.xml }")
      .build();
}

void ChessboardSource::open(const NodeEnv&) {
  views_.clear();
  next_ = 0;
  if (!p_.list.empty()) {
    cv::FileStorage fs(p_.list, cv::FileStorage::READ);
    if (!fs.isOpened()) throw RuntimeError("cannot read image list '" + p_.list + "'");
    const cv::FileNode n = fs["imagelist"];
    if (n.type() != cv::FileNode::SEQ)
      throw RuntimeError("image list '" + p_.list + "' has no 'imagelist' sequence");
    const std::filesystem::path dir = std::filesystem::path(p_.list).parent_path();
    std::vector<std::string> names;
    for (const auto& e : n) {
      const std::filesystem::path f = static_cast<std::string>(e);
      names.push_back((f.is_absolute() ? f : dir / f).string());
    }
    if (p_.mono) {
      for (const auto& f : names) views_.emplace_back(f, "");
    } else {
      if (names.size() % 2)
        throw RuntimeError("image list '" + p_.list + "' has an odd number of entries");
      for (size_t i = 0; i + 1 < names.size(); i += 2) views_.emplace_back(names[i], names[i + 1]);
    }
  } else {
    if (p_.left_glob.empty()) throw RuntimeError("give either list or left_glob");
    std::vector<cv::String> l, r;
    cv::glob(p_.left_glob, l, false);
    std::sort(l.begin(), l.end());
    const bool mono = p_.mono || p_.right_glob.empty();
    if (!mono) {
      cv::glob(p_.right_glob, r, false);
      std::sort(r.begin(), r.end());
      if (r.size() != l.size())
        throw RuntimeError("left_glob matches " + std::to_string(l.size()) +
                           " files but right_glob " + std::to_string(r.size()));
    }
    for (size_t i = 0; i < l.size(); ++i) views_.emplace_back(l[i], mono ? "" : r[i]);
  }
  if (views_.empty()) throw RuntimeError("chessboard_source: no images found");
}

void ChessboardSource::process(ProcessContext& ctx) {
  if (next_ >= views_.size()) return ctx.end_of_stream();
  const auto& [lf, rf] = views_[next_++];
  cv::Mat l = cv::imread(lf, cv::IMREAD_COLOR);
  if (l.empty()) throw RuntimeError("cannot read image '" + lf + "'");
  ctx.emit("left", std::move(l));
  if (!rf.empty()) {
    cv::Mat r = cv::imread(rf, cv::IMREAD_COLOR);
    if (r.empty()) throw RuntimeError("cannot read image '" + rf + "'");
    ctx.emit("right", std::move(r));
  }
  const auto base = [](const std::string& f) {
    return std::filesystem::path(f).filename().string();
  };
  ctx.emit("name", rf.empty() ? base(lf) : base(lf) + "|" + base(rf));
}

HF_REGISTER_NODE(ChessboardSource)

}  // namespace hf::nodes
