// Fuzzes the TFLite reader: any bytes are parsed as a model, and for a model that parses every
// tensor's element count and constant data are read. std::runtime_error is the expected
// outcome for bad bytes; a read past the file, a crash or a sanitizer report is a finding.
#include <cstdint>
#include <span>
#include <stdexcept>

#include "plugins/mediapipe_hands/tflite_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto m = handflow::mp::TfliteModel::from_bytes(std::span<const uint8_t>(data, size));
    for (int32_t t = 0; t < static_cast<int32_t>(m.tensors().size()); ++t) {
      (void)m.num_elements(t);
      if (!m.is_constant(t)) continue;
      try {
        (void)m.constant_floats(t);
        (void)m.constant_ints(t);
      } catch (const std::runtime_error&) {
      }
    }
    for (const auto& op : m.operators()) (void)handflow::mp::builtin_op_name(op.code);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
