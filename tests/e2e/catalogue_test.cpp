// nodes/CATALOGUE.md is generated from the node specs; it must match what the binary says.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/catalogue.hpp"
#include "core/registry.hpp"

namespace {

TEST(Catalogue, CommittedMarkdownIsCurrent) {
  std::ifstream in(std::string(HANDFLOW_SOURCE_DIR) + "/nodes/CATALOGUE.md");
  ASSERT_TRUE(in) << "nodes/CATALOGUE.md is missing; run: build/handflow nodes --markdown --out "
                     "nodes/CATALOGUE.md";
  std::stringstream committed;
  committed << in.rdbuf();
  std::vector<const hf::NodeSpec*> builtin;
  for (const hf::NodeSpec* s : hf::Registry::global().all())
    if (s->stage != "test") builtin.push_back(s);  // test-only nodes exist in test binaries alone
  EXPECT_EQ(committed.str(), hf::catalogue_markdown(builtin))
      << "nodes/CATALOGUE.md is out of date; run: build/handflow nodes --markdown --out "
         "nodes/CATALOGUE.md";
}

}  // namespace
