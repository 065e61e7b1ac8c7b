#include "nodes/calib/chessboard_corners.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/mat.hpp"
#include "core/registry.hpp"
#include "nodes/calib/calib_types.hpp"

namespace hf::nodes {

NodeSpec ChessboardCornersNode::spec() {
  return SpecBuilder<ChessboardCornersNode>("chessboard_corners", "calib")
      .summary("Sub-pixel chessboard inner corners in a mono view or a stereo pair.")
      .reference("Ng, Tan, Wong, Sec. III-A (calibration with a planar chessboard)")
      .input<cv::Mat>("left", "8UC3 or 8UC1 left (or only) view", {"8UC3", "8UC1"})
      .optional_input<cv::Mat>("right", "8UC3 or 8UC1 right view (mono when empty)",
                               {"8UC3", "8UC1"})
      .optional_input<std::string>("name", "name of the view, kept for the report")
      .output<ChessboardCorners>("corners", "corners of both views, or the reason for rejection")
      .param(&Params::cols, "cols", "inner corners per row", 2, 100)
      .param(&Params::rows, "rows", "inner corners per column", 2, 100)
      .param(&Params::subpix_window, "subpix_window", "cornerSubPix half window (px)", 2, 50)
      .parallel()
      .example(
          "- id: corners\n  type: chessboard_corners\n  inputs: { left: boards.left, right: "
          "boards.right, name: boards.name }\n  params: { cols: 9, rows: 6 }")
      .build();
}

namespace {

bool find(const cv::Mat& img, cv::Size pattern, int win, std::vector<cv::Point2f>& out) {
  cv::Mat gray;
  if (img.channels() == 3)
    cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
  else
    gray = img;
  if (!cv::findChessboardCorners(gray, pattern, out,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
    return false;
  cv::cornerSubPix(gray, out, cv::Size(win, win), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
  return true;
}

void check_view(const cv::Mat& m, const char* port) {
  if (m.empty() || m.depth() != CV_8U || (m.channels() != 1 && m.channels() != 3))
    throw RuntimeError(std::string("input '") + port + "': expected an 8UC3 or 8UC1 image, got " +
                       describe_mat(m));
}

}  // namespace

void ChessboardCornersNode::process(ProcessContext& ctx) {
  const cv::Mat* left = ctx.get<cv::Mat>("left");
  if (!left) return;
  check_view(*left, "left");
  const cv::Mat* right = ctx.get<cv::Mat>("right");
  if (right) check_view(*right, "right");
  const std::string* name = ctx.get<std::string>("name");

  ChessboardCorners c;
  c.name = name ? *name : "frame " + std::to_string(ctx.frame());
  c.image_size = left->size();
  c.stereo = right != nullptr;
  const cv::Size pattern(p_.cols, p_.rows);
  c.found_left = find(*left, pattern, p_.subpix_window, c.left);
  if (right) c.found_right = find(*right, pattern, p_.subpix_window, c.right);
  if (right && right->size() != left->size())
    c.reason = "left and right image sizes differ";
  else if (!c.found_left && c.stereo && !c.found_right)
    c.reason = "no chessboard in either view";
  else if (!c.found_left)
    c.reason = c.stereo ? "no chessboard in the left view" : "no chessboard";
  else if (c.stereo && !c.found_right)
    c.reason = "no chessboard in the right view";
  ctx.emit("corners", std::move(c));
}

HF_REGISTER_NODE(ChessboardCornersNode)

}  // namespace hf::nodes
