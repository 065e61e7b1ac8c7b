// Reading one image file as a source frame, checked for corruption: OpenCV decodes a truncated
// JPEG in part (the missing rows grey) with only a libjpeg warning on stderr, so a cut file
// would pass as a frame. A JPEG must end with its end-of-image marker (FF D9), a PNG with its
// IEND chunk; a file that does not, or that does not decode, is corrupt and the reason says why.
// Sources report such frames with ProcessContext::corrupt_input (counted, --strict: an error).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <span>
#include <string>

namespace hf::nodes {

// "" when the encoded bytes end as their format requires (or the format is not JPEG or PNG),
// else why not ("truncated JPEG (no end-of-image marker)").
std::string truncation_problem(std::span<const uint8_t> bytes);

// Reads and decodes `path` (cv::IMREAD_* `flags`). On success returns the image and leaves
// `problem` empty; otherwise returns an empty Mat and `problem` says why (missing, unreadable,
// truncated, not an image).
cv::Mat read_image_file(const std::string& path, int flags, std::string& problem);

}  // namespace hf::nodes
