// Run-time CPU features, for nodes built for the x86-64 baseline with AVX2 paths in functions
// marked __attribute__((target("avx2"))). HF_X86_AVX2 is defined where such functions compile
// (GCC or Clang on x86-64); cpu_has_avx2() says whether this CPU may run them.
#pragma once

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define HF_X86_AVX2 1
#endif

namespace hf::nodes {

// True when the CPU has AVX2 (always false without HF_X86_AVX2). Checked once; safe to call from
// static initialisers (cpu_init first).
inline bool cpu_has_avx2() {
#ifdef HF_X86_AVX2
  static const bool has = (__builtin_cpu_init(), __builtin_cpu_supports("avx2"));
  return has;
#else
  return false;
#endif
}

}  // namespace hf::nodes
