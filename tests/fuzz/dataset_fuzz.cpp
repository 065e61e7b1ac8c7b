// Fuzzes the dataset readers: the first byte picks the reader and the rest is the file:
//   0 meta.json of a render-dataset folder (parse_dataset_meta)
//   1 truth.jsonl, one GroundTruth per line (parse_truth)
//   2 the SR305 fingertip labels (eval::read_fingertip_labels, through a memfd: it reads a path)
// RuntimeError naming the file is the expected outcome for bad input.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "nodes/eval/sr305_eval.hpp"
#include "nodes/synth/dataset_source.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 3) {
      case 0: {
        std::istringstream in(text);
        (void)hf::synth::parse_dataset_meta(in, "meta.json");
        break;
      }
      case 1: {
        std::istringstream in(text);
        (void)hf::synth::parse_truth(in, "truth.jsonl");
        break;
      }
      default: {
        const int fd = memfd_create("labels", MFD_CLOEXEC);
        if (fd < 0) return 0;
        if (write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size())) {
          try {
            (void)hf::eval::read_fingertip_labels("/proc/self/fd/" + std::to_string(fd));
          } catch (...) {
            close(fd);
            throw;
          }
        }
        close(fd);
      }
    }
  } catch (const hf::RuntimeError&) {
  }
  return 0;
}
