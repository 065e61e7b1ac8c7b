// Test access to the real data folder (core/data.hpp): skip when it is missing on a developer
// machine, fail when it is missing in CI.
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
