// Linked into the programs that run graphs (the handflow binary, the tests, the benchmarks), not
// into libhandflow_core: the allocator tuning of tune_allocator() (core/mat.hpp) is process-wide,
// so a program opts in; this object does so before main().
#include "core/mat.hpp"

namespace {
struct TuneAllocator {
  TuneAllocator() { hf::tune_allocator(); }
} const tune_allocator_at_start;
}  // namespace
