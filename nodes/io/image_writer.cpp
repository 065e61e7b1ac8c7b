#include "nodes/io/image_writer.hpp"
#include "core/registry.hpp"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>

#include "nodes/io/staged_file.hpp"

namespace hf::nodes {

std::string frame_file_name(const std::string& pattern, int64_t frame) {
  char buf[4096];
  std::snprintf(buf, sizeof buf, pattern.c_str(), static_cast<long long>(frame));
  return buf;
}

NodeSpec ImageWriter::spec() {
  return SpecBuilder<ImageWriter>("image_writer", "io")
      .summary(
          "Writes each image to a file named from the frame index (PNG/JPEG/... by extension).")
      .input<cv::Mat>("image", "any image; empty packets are skipped")
      .path(&Params::path, "path", "printf pattern of the frame index, e.g. frames/%06d.png",
            PathRole::output)
      .param(&Params::every, "every", "write one frame in N", 1, 1e9)
      .example(
          "- id: frames\n  type: image_writer\n  inputs: { image: render.overlay }\n"
          "  params: { path: \"overlay/%06d.png\", every: 10 }")
      .parallel()
      .build();
}

void ImageWriter::open(const NodeEnv& env) {
  int conversions = 0;
  for (size_t i = 0; i + 1 < p_.path.size(); ++i)
    if (p_.path[i] == '%') {
      if (p_.path[i + 1] == '%')
        ++i;
      else
        ++conversions;
    }
  if (conversions != 1)
    throw RuntimeError("path '" + p_.path +
                       "' must contain exactly one integer conversion such as %06d");
  env_ = env;
}

void ImageWriter::process(ProcessContext& ctx) {
  const cv::Mat* img = ctx.get<cv::Mat>("image");
  if (!img || img->empty() || ctx.frame() % p_.every != 0) return;
  StagedFile f(env_.output_path(frame_file_name(p_.path, ctx.frame())));
  bool ok = false;
  try {
    ok = cv::imwrite(f.staging().string(), *img);
  } catch (const cv::Exception& e) {
    throw RuntimeError("cannot write '" + f.final_path().string() + "': " + e.what());
  }
  if (!ok)
    throw RuntimeError("cannot write '" + f.final_path().string() + "' (" + describe_mat(*img) +
                       ")");
  f.commit();
}

HF_REGISTER_NODE(ImageWriter)

}  // namespace hf::nodes
