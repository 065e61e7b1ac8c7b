// docs/outputs.md documents the JSON form (what jsonl_writer writes) of every packet type a port
// can carry: each type with a JSON form (PortSpec::json) has a section headed "### `TypeName`".
// A new type with a JSON form and no section fails here, naming the type and a port emitting it;
// a section for a type no port carries any more fails too.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "core/plugin.hpp"
#include "core/registry.hpp"
#include "tests/common/test_data.hpp"
#include "tests/e2e/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using hf::e2e::read_text;

// Type name -> one "node_type.port" carrying it (for the message; an output when one emits it),
// for every port type with a JSON form. Test-only nodes are left out: they exist in test binaries
// alone.
void add_json_types(const hf::Registry& reg, std::map<std::string, std::string>& types) {
  for (const bool outputs : {true, false})
    for (const hf::NodeSpec* s : reg.all()) {
      if (s->stage == "test") continue;
      for (const hf::PortSpec& p : outputs ? s->outputs : s->inputs)
        if (p.json) types.emplace(p.type, s->name + "." + p.name);
    }
}

// The type names of the "### `TypeName`" headings of a markdown text.
std::set<std::string> type_sections(const std::string& markdown) {
  std::set<std::string> out;
  std::istringstream in(markdown);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("### `", 0) != 0) continue;
    const size_t end = line.find('`', 5);
    if (end != std::string::npos) out.insert(line.substr(5, end - 5));
  }
  return out;
}

// Every type of `types` without a section in `markdown`, one line each.
std::string missing_sections(const std::string& markdown,
                             const std::map<std::string, std::string>& types) {
  const std::set<std::string> documented = type_sections(markdown);
  std::string missing;
  for (const auto& [type, port] : types)
    if (!documented.count(type))
      missing += "  " + type + " (e.g. " + port + ") has no \"### `" + type + "`\" section\n";
  return missing;
}

// The built-in nodes' types, plus the MediaPipe plugin's when it is built (required in CI, as
// graph_files_test requires it). Computed once: a plugin loads once per process, so a second
// registry would get nothing from it.
struct JsonTypes {
  std::map<std::string, std::string> types;
  bool plugin_loaded = false;
};
const JsonTypes& json_types() {
  static const JsonTypes all = [] {
    JsonTypes t;
    add_json_types(hf::Registry::global(), t.types);
    const fs::path plugin = fs::path(HANDFLOW_PLUGIN_DIR) / "mediapipe_hands.so";
    t.plugin_loaded = fs::exists(plugin);
    if (t.plugin_loaded) {
      static hf::Registry reg;  // not the global one: the catalogue test lists that one
      hf::load_plugin(plugin, reg);
      add_json_types(reg, t.types);
    }
    return t;
  }();
  return all;
}

const fs::path kDoc = fs::path(HANDFLOW_SOURCE_DIR) / "docs" / "outputs.md";

TEST(OutputsDoc, EveryTypeWithAJsonFormHasASection) {
  const auto& [types, plugin_loaded] = json_types();
  if (!plugin_loaded && hf::in_ci()) FAIL() << "the MediaPipe plugin is not built";
  // A few known ones must be among them (an input-only type too), or the enumeration broke.
  for (const char* t : {"Mat", "string", "HandPose", "HandPoseEstimate", "SwipeEvent"})
    EXPECT_TRUE(types.count(t)) << t << " not found among the ports' types";
  EXPECT_FALSE(types.count("any"));
  ASSERT_TRUE(fs::exists(kDoc));
  EXPECT_EQ(missing_sections(read_text(kDoc), types), "")
      << "docs/outputs.md: document every JSON form (fields, units, conventions, emitters)";
}

TEST(OutputsDoc, EverySectionIsAPortType) {
  const auto& [types, plugin_loaded] = json_types();
  if (!plugin_loaded) {
    if (hf::in_ci()) FAIL() << "the MediaPipe plugin is not built";
    GTEST_SKIP() << "the MediaPipe plugin is not built: its types' sections cannot be checked";
  }
  for (const std::string& t : type_sections(read_text(kDoc))) {
    EXPECT_TRUE(types.count(t)) << "docs/outputs.md documents `" << t
                                << "`, which no port with a JSON form carries";
  }
}

// The check itself: a section taken out of the committed document is reported by name.
TEST(OutputsDoc, AMissingSectionIsNamed) {
  const std::string doc = read_text(kDoc);
  const std::string heading = "### `SwipeEvent`";
  const size_t at = doc.find(heading);
  ASSERT_NE(at, std::string::npos);
  std::string cut = doc;
  cut.erase(at, heading.size());
  const std::map<std::string, std::string> types{{"SwipeEvent", "swipe_detector.event"},
                                                 {"Mat", "to_grey.image"}};
  EXPECT_EQ(missing_sections(cut, types),
            "  SwipeEvent (e.g. swipe_detector.event) has no \"### `SwipeEvent`\" section\n");
  EXPECT_EQ(missing_sections(doc, types), "");
}

}  // namespace
