#include "nodes/io/image_writer.hpp"
#include "core/log.hpp"
#include "core/registry.hpp"

#include <opencv2/imgcodecs.hpp>

#include "nodes/io/staged_file.hpp"

namespace hf::nodes {

namespace {
// A wider field is never a file name anyone wants, and an unbounded one would let a pattern
// ask for gigabytes of padding.
constexpr int kMaxWidth = 64;
}  // namespace

std::string FramePattern::parse(const std::string& pattern, FramePattern& out) {
  FramePattern p;
  bool found = false;
  for (size_t i = 0; i < pattern.size(); ++i) {
    const char c = pattern[i];
    if (c != '%') {
      (found ? p.suffix : p.prefix) += c;
      continue;
    }
    const size_t start = i++;
    if (i < pattern.size() && pattern[i] == '%') {
      (found ? p.suffix : p.prefix) += '%';
      continue;
    }
    bool zero = false;
    if (i < pattern.size() && pattern[i] == '0') {
      zero = true;
      ++i;
    }
    int width = 0;
    const size_t digits = i;
    while (i < pattern.size() && pattern[i] >= '0' && pattern[i] <= '9') {
      width = width * 10 + (pattern[i] - '0');
      if (width > kMaxWidth)
        return "has a field width above " + std::to_string(kMaxWidth) + " at '" +
               pattern.substr(start, i + 1 - start) + "'";
      ++i;
    }
    if (zero && i == digits) return "has '%0' without a width; write %0Nd, e.g. %06d";
    if (i >= pattern.size() || pattern[i] != 'd') {
      const std::string conv = pattern.substr(start, i + 1 - start);
      return "has '" + conv +
             "', which is not a frame-index conversion; only %d, %Nd and %0Nd are allowed (%% "
             "for a literal '%')";
    }
    if (found) return "has more than one frame-index conversion; it must have exactly one";
    found = true;
    p.width = width;
    p.zero_pad = zero;
  }
  if (!found)
    return "has no frame-index conversion (%d, %Nd or %0Nd, e.g. %06d), so every frame would "
           "overwrite the same file";
  out = std::move(p);
  return "";
}

std::string FramePattern::name(int64_t frame) const {
  std::string digits = std::to_string(frame < 0 ? -frame : frame);
  const size_t sign = frame < 0 ? 1 : 0;
  const size_t w = static_cast<size_t>(width);
  if (zero_pad && digits.size() + sign < w) digits.insert(0, w - digits.size() - sign, '0');
  if (sign) digits.insert(0, 1, '-');
  if (digits.size() < w) digits.insert(0, w - digits.size(), ' ');
  return prefix + digits + suffix;
}

NodeSpec ImageWriter::spec() {
  return SpecBuilder<ImageWriter>("image_writer", "io")
      .summary(
          "Writes each image to a file named from the frame index (PNG/JPEG/... by extension).")
      .input<cv::Mat>("image", "any image; empty packets are skipped")
      .path(&Params::path, "path",
            "file name with one frame-index conversion %d, %Nd or %0Nd (%% for '%'), e.g. "
            "frames/%06d.png",
            PathRole::output)
      .param(&Params::every, "every", "write one frame in N", 1, 1e9)
      .check([](const Params& p) -> std::optional<ParamIssue> {
        FramePattern pattern;
        if (std::string why = FramePattern::parse(p.path, pattern); !why.empty())
          return ParamIssue{"path", why};
        return std::nullopt;
      })
      .example(
          "- id: frames\n  type: image_writer\n  inputs: { image: render.overlay }\n"
          "  params: { path: \"overlay/%06d.png\", every: 10 }")
      .parallel()
      .build();
}

void ImageWriter::open(const NodeEnv& env) {
  // Validation has checked the pattern; a node built without it (a test) fails here instead.
  if (std::string why = FramePattern::parse(p_.path, pattern_); !why.empty())
    throw RuntimeError("path '" + p_.path + "' " + why);
  env_ = env;
}

void ImageWriter::process(ProcessContext& ctx) {
  const cv::Mat* img = ctx.get<cv::Mat>("image");
  if (!img || img->empty() || ctx.frame() % p_.every != 0) return;
  StagedFile f(env_.output_path(pattern_.name(ctx.frame())));
  bool ok = false;
  f.create_for_library();
  try {
    ok = cv::imwrite(f.staging().string(), *img);
  } catch (const cv::Exception& e) {
    throw RuntimeError("cannot write '" + f.final_path().string() + "': " + e.what());
  }
  if (!ok) throw RuntimeError(f.failure("OpenCV could not write the " + describe_mat(*img)));
  f.commit();
  ++written_;
}

void ImageWriter::close() {
  if (written_ > 0)
    log().info("wrote {} image file(s) to {}", written_.load(), env_.output_path(p_.path).string());
}

HF_REGISTER_NODE(ImageWriter)

}  // namespace hf::nodes
