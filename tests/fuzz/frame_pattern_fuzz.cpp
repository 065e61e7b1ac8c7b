// Fuzzes image_writer's path pattern: any text is parsed as a FramePattern; one that parses must
// name frames as prefix + the number (padded as asked) + suffix, for any frame index, never
// going through printf.
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>

#include "nodes/io/image_writer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  hf::nodes::FramePattern p;
  if (!hf::nodes::FramePattern::parse(text, p).empty()) return 0;
  for (const int64_t f :
       {int64_t{0}, int64_t{7}, int64_t{123456}, std::numeric_limits<int64_t>::max()}) {
    const std::string name = p.name(f);
    const std::string digits = std::to_string(f);
    if (name.size() < p.prefix.size() + p.suffix.size() + digits.size()) std::abort();
    if (name.compare(0, p.prefix.size(), p.prefix) != 0) std::abort();
    if (name.compare(name.size() - p.suffix.size(), p.suffix.size(), p.suffix) != 0) std::abort();
    const std::string middle =
        name.substr(p.prefix.size(), name.size() - p.prefix.size() - p.suffix.size());
    if (middle.size() < digits.size() ||
        middle.compare(middle.size() - digits.size(), digits.size(), digits) != 0)
      std::abort();
    if (p.width > 0 && middle.size() < static_cast<size_t>(p.width)) std::abort();
    if (middle.size() > digits.size() && middle.size() != static_cast<size_t>(p.width))
      std::abort();
  }
  return 0;
}
