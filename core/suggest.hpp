// "Did you mean": the names closest to a mistyped one (commands, options, node types, node ids,
// parameters).
#pragma once

#include <string>
#include <vector>

namespace hf {

// Up to `n` of `candidates` nearest to `word` by edit distance (a candidate that contains the
// word, or is contained in it, counts as distance 1), nearest first; none farther than
// max(3, |word| / 2) edits.
std::vector<std::string> closest_names(const std::string& word,
                                       const std::vector<std::string>& candidates, size_t n = 3);

// "; did you mean: a, b?" for closest_names(word, candidates), or "" when none is close.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace hf
