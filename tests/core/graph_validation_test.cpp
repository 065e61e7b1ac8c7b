// One test per class of graph-file error: the message names file:line:column and what was expected.
#include <gtest/gtest.h>

#include "core/graph_config.hpp"
#include "tests/core/test_nodes.hpp"

namespace hf::test {
namespace {

// The ConfigError message for a graph, or "" when it is valid.
std::string error_of(const std::string& yaml, const std::vector<std::string>& sets = {},
                     const std::vector<std::string>& swaps = {}) {
  try {
    GraphConfig g = parse_graph(yaml, "g.yaml");
    for (const auto& s : swaps) apply_swap(g, s, nullptr);
    for (const auto& s : sets) apply_set(g, s);
    validate(g, Registry::global());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kValid = R"(graph: ok
nodes:
  - id: src
    type: test_source
    params: { frames: 10 }
  - id: sink
    type: null_sink
    inputs: { in: src.image }
)";

TEST(GraphValidation, ValidGraphPasses) {
  EXPECT_EQ(error_of(kValid), "");
}

TEST(GraphValidation, BadYamlNamesLineAndColumn) {
  const std::string e = error_of("graph: x\nnodes:\n  - id: a\n    type: [unclosed\n");
  EXPECT_NE(e.find("g.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("invalid YAML"), std::string::npos) << e;
  EXPECT_NE(error_of("graph: x\nnodes: [\n  {id: a\n").find("invalid YAML"), std::string::npos);
}

TEST(GraphValidation, UnknownTypeListsClosestNames) {
  std::string y = kValid;
  y.replace(y.find("null_sink"), 9, "nul_sink");
  const std::string e = error_of(y);
  EXPECT_NE(e.find("g.yaml:7:11: unknown node type 'nul_sink'; did you mean: null_sink"),
            std::string::npos)
      << e;
}

TEST(GraphValidation, UnknownInputPortListsThePorts) {
  std::string y = kValid;
  y.replace(y.find("{ in: src.image }"), 17, "{ input: src.image }");
  const std::string e = error_of(y);
  EXPECT_NE(e.find("g.yaml:8:22: node 'sink' (null_sink) has no input 'input'; its inputs are: in"),
            std::string::npos)
      << e;
}

TEST(GraphValidation, UnknownOutputPortListsTheOutputs) {
  std::string y = kValid;
  y.replace(y.find("src.image"), 9, "src.picture");
  const std::string e = error_of(y);
  EXPECT_NE(
      e.find(
          "g.yaml:8:19: node 'src' (test_source) has no output 'picture'; its outputs are: image"),
      std::string::npos)
      << e;
}

TEST(GraphValidation, UnknownNodeReferenceSuggestsIds) {
  std::string y = kValid;
  y.replace(y.find("src.image"), 9, "scr.image");
  const std::string e = error_of(y);
  EXPECT_NE(
      e.find("g.yaml:8:19: input 'in' of node 'sink' reads unknown node 'scr'; did you mean: src"),
      std::string::npos)
      << e;
}

TEST(GraphValidation, UnknownParameterListsKnownOnes) {
  std::string y = kValid;
  y.replace(y.find("frames: 10"), 10, "frame: 10");
  const std::string e = error_of(y);
  EXPECT_NE(e.find("g.yaml:5:22: unknown parameter 'frame' for node 'src' (test_source); did "
                   "you mean: frames? (its parameters: frames, width"),
            std::string::npos)
      << e;
}

TEST(GraphValidation, TypeMismatchNamesBothEnds) {
  const std::string e = error_of(R"(graph: t
nodes:
  - { id: src, type: test_source }
  - id: sink
    type: test_counting_sink
    inputs: { in: src.image }
)");
  EXPECT_NE(e.find("g.yaml:6:19: type mismatch: input 'in' of node 'sink' expects int, but "
                   "'src.image' gives Mat"),
            std::string::npos)
      << e;
}

TEST(GraphValidation, TypeFlowsThroughPassThroughNodes) {
  const std::string e = error_of(R"(graph: t
nodes:
  - { id: src, type: test_source }
  - { id: id, type: identity, inputs: { in: src.image } }
  - { id: sink, type: test_counting_sink, inputs: { in: id.out } }
)");
  EXPECT_NE(e.find("g.yaml:5:57: type mismatch"), std::string::npos) << e;
  EXPECT_NE(e.find("gives Mat"), std::string::npos) << e;
}

TEST(GraphValidation, MissingInputNamesPortAndType) {
  const std::string e = error_of(R"(graph: t
nodes:
  - { id: src, type: test_source }
  - { id: j, type: test_join2, inputs: { a: src.image } }
)");
  EXPECT_NE(e.find("g.yaml:4:11: missing input 'b' of node 'j' (test_join2, expects any"),
            std::string::npos)
      << e;
}

TEST(GraphValidation, OutOfRangeValueNamesTheRange) {
  std::string y = kValid;
  y.replace(y.find("frames: 10"), 10, "frames: 10, width: 0");
  const std::string e = error_of(y);
  EXPECT_NE(e.find("g.yaml:5:34: parameter 'width' of node 'src' must be within [1, 16384], got 0"),
            std::string::npos)
      << e;
}

TEST(GraphValidation, WrongValueTypeIsReported) {
  std::string y = kValid;
  y.replace(y.find("frames: 10"), 10, "frames: many");
  const std::string e = error_of(y);
  EXPECT_NE(e.find("g.yaml:5:23: parameter 'frames' of node 'src' (test_source) expects int, "
                   "got 'many'"),
            std::string::npos)
      << e;
}

TEST(GraphValidation, BadChoiceListsTheChoices) {
  std::string y = kValid;
  y.replace(y.find("frames: 10"), 10, "pattern: zebra");
  const std::string e = error_of(y);
  EXPECT_NE(e.find("must be one of gradient|checker|noise|black"), std::string::npos) << e;
}

TEST(GraphValidation, CycleWithoutPrevIsRejectedAndPrevAccepted) {
  const char* cyc = R"(graph: c
nodes:
  - { id: src, type: test_source }
  - { id: a, type: test_join2, inputs: { a: src.image, b: b.out } }
  - { id: b, type: identity, inputs: { in: a.out } }
  - { id: sink, type: null_sink, inputs: { in: b.out } }
)";
  const std::string e = error_of(cyc);
  EXPECT_NE(e.find("cycle without @prev: a -> b -> a"), std::string::npos) << e;
  EXPECT_NE(e.find("g.yaml:5:44: cycle"), std::string::npos) << e;  // b reading a closes the cycle
  std::string ok = cyc;
  ok.replace(ok.find("b: b.out"), 8, "b: b.out@prev");
  EXPECT_EQ(error_of(ok), "");
}

TEST(GraphValidation, DuplicateIdAndMissingKeys) {
  EXPECT_NE(
      error_of(
          "graph: d\nnodes:\n  - { id: a, type: test_source }\n  - { id: a, type: test_source }\n")
          .find("g.yaml:4:11: duplicate node id 'a' (first defined at g.yaml:3:11)"),
      std::string::npos);
  EXPECT_NE(error_of("graph: d\nnodes:\n  - { id: a }\n").find("node has no 'type'"),
            std::string::npos);
  EXPECT_NE(error_of("nodes:\n  - { id: a, type: test_source }\n").find("missing 'graph: <name>'"),
            std::string::npos);
  EXPECT_NE(
      error_of("graph: x\nnodez: []\n").find("g.yaml:2:1: unknown key 'nodez' in a graph file"),
      std::string::npos);
}

TEST(GraphValidation, SetOverridesAndIsChecked) {
  EXPECT_EQ(error_of(kValid, {"src.frames=20"}), "");
  EXPECT_NE(error_of(kValid, {"src.width=0"})
                .find("--set src.width=0: parameter 'width' of node 'src' must be within"),
            std::string::npos);
  EXPECT_NE(error_of(kValid, {"nope.width=3"}).find("no node 'nope'"), std::string::npos);
  EXPECT_NE(error_of(kValid, {"src.wdth=3"}).find("--set src.wdth=3: unknown parameter 'wdth'"),
            std::string::npos);
  EXPECT_NE(error_of(kValid, {"srcwidth"}).find("expected --set node_id.param=value"),
            std::string::npos);
}

TEST(GraphValidation, SwapReplacesTypeAndChecksPorts) {
  EXPECT_EQ(error_of(kValid, {}, {"sink=test_recorder"}), "");
  EXPECT_NE(
      error_of(kValid, {}, {"sink=null_snk"})
          .find("--swap sink=null_snk: unknown node type 'null_snk'; did you mean: null_sink"),
      std::string::npos);
  EXPECT_NE(error_of(kValid, {}, {"sink=test_join2"})
                .find("node 'sink' (test_join2) has no input 'in'; its inputs are: a, b"),
            std::string::npos);
}

TEST(GraphValidation, DotShowsNodesAndFeedbackEdges) {
  GraphConfig g = parse_graph(R"(graph: c
nodes:
  - { id: src, type: test_source }
  - { id: acc, type: test_accumulate, inputs: { tick: src.image, prev: acc.sum@prev } }
  - { id: sink, type: null_sink, inputs: { in: acc.sum } }
)",
                              "g.yaml");
  const std::string dot = to_dot(validate(g, Registry::global()));
  EXPECT_NE(dot.find("\"src\" -> \"acc\" [label=\"image -> tick\"]"), std::string::npos) << dot;
  EXPECT_NE(dot.find("\"acc\" -> \"acc\" [label=\"sum -> prev\", style=dashed"), std::string::npos)
      << dot;
}

}  // namespace
}  // namespace hf::test
