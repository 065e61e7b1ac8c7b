// Node parameters: typed, with default, range and a one-line doc, bound to a field of the node's
// own `Params` struct. The spec of each parameter lives in one place (the node's spec()), and the
// same description drives validation, `--set`, and the catalogue.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace hf {

enum class ParamKind { boolean, integer, number, string, list };
const char* to_string(ParamKind k);

using ParamValue = std::variant<bool, int64_t, double, std::string, std::vector<double>>;
std::string to_string(const ParamValue& v);

// What a string parameter names on disk; output paths resolve under the run's output folder.
enum class PathRole { none, input, output };

struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::integer;
  ParamValue default_value;
  std::optional<double> min, max;    // inclusive; for lists, applies to every element
  std::vector<std::string> choices;  // for strings: the allowed values (empty = any)
  std::string doc;
  PathRole path = PathRole::none;
  // Writes a checked value into the node's Params struct (type-erased).
  std::function<void(void* params, const ParamValue&)> set;

  // Empty when `v` is acceptable, else what is wrong ("must be within [0, 10]").
  std::string check(const ParamValue& v) const;
  std::string range_text() const;  // "[0, 10]", "one of a|b", or ""
};

// Binds a C++ field type to a ParamKind.
template <class F>
struct ParamTraits;
template <>
struct ParamTraits<bool> {
  static constexpr ParamKind kind = ParamKind::boolean;
  static ParamValue to(bool v) { return v; }
  static bool from(const ParamValue& v) { return std::get<bool>(v); }
};
template <>
struct ParamTraits<int> {
  static constexpr ParamKind kind = ParamKind::integer;
  static ParamValue to(int v) { return int64_t{v}; }
  static int from(const ParamValue& v) { return static_cast<int>(std::get<int64_t>(v)); }
};
template <>
struct ParamTraits<int64_t> {
  static constexpr ParamKind kind = ParamKind::integer;
  static ParamValue to(int64_t v) { return v; }
  static int64_t from(const ParamValue& v) { return std::get<int64_t>(v); }
};
template <>
struct ParamTraits<double> {
  static constexpr ParamKind kind = ParamKind::number;
  static ParamValue to(double v) { return v; }
  static double from(const ParamValue& v) { return std::get<double>(v); }
};
template <>
struct ParamTraits<float> {
  static constexpr ParamKind kind = ParamKind::number;
  static ParamValue to(float v) { return double{v}; }
  static float from(const ParamValue& v) { return static_cast<float>(std::get<double>(v)); }
};
template <>
struct ParamTraits<std::string> {
  static constexpr ParamKind kind = ParamKind::string;
  static ParamValue to(const std::string& v) { return v; }
  static std::string from(const ParamValue& v) { return std::get<std::string>(v); }
};
template <>
struct ParamTraits<std::vector<double>> {
  static constexpr ParamKind kind = ParamKind::list;
  static ParamValue to(const std::vector<double>& v) { return v; }
  static std::vector<double> from(const ParamValue& v) { return std::get<std::vector<double>>(v); }
};

// A parameter value as written by a user: YAML text (from the graph file or `--set k=v`), with
// where it came from for error messages.
struct ParamSource {
  std::string text;      // a YAML scalar or flow sequence, e.g. "55", "true", "[1, 2]"
  std::string location;  // "graphs/x.yaml:12:20" or "--set segment.radius_px=60"
};

// Parses user text into the kind the parameter wants; throws ConfigError naming `where`.
ParamValue parse_param(const ParamSpec& spec, const std::string& text, const std::string& where);

// Expands ${VAR} and ${VAR:-default} from the environment in string parameters.
std::string expand_env(const std::string& s);

}  // namespace hf
