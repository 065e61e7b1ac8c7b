// Test access to the real data folder (core/data.hpp): skip when it is missing on a developer
// machine, fail when it is missing in CI. A test that reads the folder also states how much it
// must have read (HF_REQUIRE_COUNT), so an empty or partial folder cannot pass by running a loop
// zero times.
#pragma once

#include <gtest/gtest.h>

#include "core/data.hpp"

// Puts the path of `sub` (relative to the data folder) in `var`, or skips/fails the test.
#define HF_REQUIRE_DATA(var, sub)                                             \
  const std::filesystem::path var = ::hf::data_dir() / (sub);                 \
  if (!std::filesystem::exists(var)) {                                        \
    if (::hf::in_ci()) FAIL() << "real data missing in CI: " << var;          \
    GTEST_SKIP() << "real data not found: " << var << " (set HANDFLOW_DATA)"; \
  }

// The test read `got` items (images, labels, sequences...) where the data README lists
// `expected`: fewer is a failure in CI and wherever some were read (a partial folder); none read
// outside CI skips, as a missing folder does.
#define HF_REQUIRE_COUNT(got, expected, what)                                                      \
  do {                                                                                             \
    const auto hf_got_ = static_cast<long long>(got);                                              \
    const auto hf_expected_ = static_cast<long long>(expected);                                    \
    if (hf_got_ < hf_expected_) {                                                                  \
      if (::hf::in_ci() || hf_got_ > 0)                                                            \
        FAIL() << "read " << hf_got_ << " " << (what) << ", the data folder (" << ::hf::data_dir() \
               << ") must give " << hf_expected_;                                                  \
      GTEST_SKIP() << "no " << (what) << " in " << ::hf::data_dir() << " (set HANDFLOW_DATA)";     \
    }                                                                                              \
  } while (0)
