#include "core/registry.hpp"

#include <algorithm>
#include <numeric>

#include "core/suggest.hpp"

namespace hf {

Registry& Registry::global() {
  static Registry r;
  return r;
}

void Registry::add(NodeSpec spec, const std::string& origin) {
  std::lock_guard lock(mu_);
  if (spec.name.empty()) throw ConfigError(origin + ": a node spec has no name");
  if (!spec.factory)
    throw ConfigError(origin + ": node '" + spec.name + "' has no factory (call build())");
  if (auto it = origin_.find(spec.name); it != origin_.end())
    throw ConfigError(origin + ": node type '" + spec.name + "' is already registered by " +
                      it->second);
  origin_[spec.name] = origin;
  const std::string name = spec.name;
  specs_.emplace(name, std::move(spec));
}

const NodeSpec* Registry::find(const std::string& name) const {
  std::lock_guard lock(mu_);
  auto it = specs_.find(name);
  return it == specs_.end() ? nullptr : &it->second;
}

const NodeSpec& Registry::get(const std::string& name) const {
  if (const NodeSpec* s = find(name)) return *s;
  std::string msg = "unknown node type '" + name + "'";
  const auto near = closest(name);
  for (size_t i = 0; i < near.size(); ++i) msg += (i ? ", " : "; did you mean: ") + near[i];
  if (!near.empty()) msg += "?";
  throw ConfigError(msg);
}

std::vector<const NodeSpec*> Registry::all() const {
  std::lock_guard lock(mu_);
  std::vector<const NodeSpec*> v;
  for (const auto& [_, s] : specs_) v.push_back(&s);
  return v;
}

std::vector<std::string> Registry::closest(const std::string& name, size_t n) const {
  std::vector<std::string> names;
  {
    std::lock_guard lock(mu_);
    for (const auto& [k, _] : specs_) names.push_back(k);
  }
  return closest_names(name, names, n);
}

std::vector<std::string> closest_names(const std::string& word,
                                       const std::vector<std::string>& candidates, size_t n) {
  std::vector<std::pair<size_t, std::string>> scored;
  for (const auto& k : candidates) {
    size_t d = edit_distance(word, k);
    // A name that contains the query (or the reverse) is a good hint whatever its length.
    if (!word.empty() && (k.find(word) != std::string::npos || word.find(k) != std::string::npos))
      d = std::min<size_t>(d, 1);
    scored.emplace_back(d, k);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  const size_t limit = std::max<size_t>(3, word.size() / 2);
  for (const auto& [d, k] : scored)
    if (out.size() < n && d <= limit && std::find(out.begin(), out.end(), k) == out.end())
      out.push_back(k);
  return out;
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const auto near = closest_names(word, candidates);
  std::string s;
  for (size_t i = 0; i < near.size(); ++i) s += (i ? ", " : "; did you mean: ") + near[i];
  return near.empty() ? s : s + "?";
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), 0);
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace hf
