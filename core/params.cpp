#include "core/params.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/error.hpp"

namespace hf {

const char* to_string(ParamKind k) {
  switch (k) {
    case ParamKind::boolean:
      return "bool";
    case ParamKind::integer:
      return "int";
    case ParamKind::number:
      return "double";
    case ParamKind::string:
      return "string";
    case ParamKind::list:
      return "list";
  }
  return "?";
}

namespace {
std::string number_text(double d) {
  std::ostringstream o;
  o << d;
  return o.str();
}
}  // namespace

std::string to_string(const ParamValue& v) {
  struct V {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return number_text(d); }
    std::string operator()(const std::string& s) const { return "\"" + s + "\""; }
    std::string operator()(const std::vector<double>& l) const {
      std::string out = "[";
      for (size_t i = 0; i < l.size(); ++i) out += (i ? ", " : "") + number_text(l[i]);
      return out + "]";
    }
  };
  return std::visit(V{}, v);
}

std::string ParamSpec::range_text() const {
  if (!choices.empty()) {
    std::string s = "one of ";
    for (size_t i = 0; i < choices.size(); ++i) s += (i ? "|" : "") + choices[i];
    return s;
  }
  if (!min && !max) return "";
  return "[" + (min ? number_text(*min) : std::string("-inf")) + ", " +
         (max ? number_text(*max) : std::string("inf")) + "]";
}

std::string ParamSpec::check(const ParamValue& v) const {
  auto in_range = [&](double x) { return (!min || x >= *min) && (!max || x <= *max); };
  if (auto* i = std::get_if<int64_t>(&v); i && !in_range(static_cast<double>(*i)))
    return "must be within " + range_text();
  if (auto* d = std::get_if<double>(&v); d && (!std::isfinite(*d) || !in_range(*d)))
    return "must be a finite number within " +
           (range_text().empty() ? "(-inf, inf)" : range_text());
  if (auto* l = std::get_if<std::vector<double>>(&v))
    for (double x : *l)
      if (!in_range(x)) return "must have every element within " + range_text();
  if (auto* s = std::get_if<std::string>(&v); s && !choices.empty()) {
    for (const auto& c : choices)
      if (c == *s) return "";
    return "must be " + range_text();
  }
  return "";
}

namespace {
[[noreturn]] void bad(const ParamSpec& spec, const std::string& text, const std::string& where) {
  throw ConfigError(where, "parameter '" + spec.name + "' expects " + to_string(spec.kind) +
                               ", got '" + text + "'");
}

bool parse_double(const std::string& t, double& out) {
  if (t.empty()) return false;
  char* end = nullptr;
  out = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size();
}
}  // namespace

ParamValue parse_param(const ParamSpec& spec, const std::string& text, const std::string& where) {
  switch (spec.kind) {
    case ParamKind::boolean:
      if (text == "true" || text == "True" || text == "yes" || text == "on" || text == "1")
        return true;
      if (text == "false" || text == "False" || text == "no" || text == "off" || text == "0")
        return false;
      bad(spec, text, where);
    case ParamKind::integer: {
      double d = 0;
      if (!parse_double(text, d) || d != std::floor(d) || std::fabs(d) > 9.0e15)
        bad(spec, text, where);
      return static_cast<int64_t>(d);
    }
    case ParamKind::number: {
      double d = 0;
      if (!parse_double(text, d)) bad(spec, text, where);
      return d;
    }
    case ParamKind::string:
      return expand_env(text);
    case ParamKind::list: {
      YAML::Node n;
      try {
        n = YAML::Load(text);
      } catch (const YAML::Exception&) {
        bad(spec, text, where);
      }
      std::vector<double> out;
      if (n.IsScalar()) n = YAML::Load("[" + text + "]");
      if (!n.IsSequence()) bad(spec, text, where);
      for (const auto& e : n) {
        double d = 0;
        if (!e.IsScalar() || !parse_double(e.Scalar(), d)) bad(spec, text, where);
        out.push_back(d);
      }
      return out;
    }
  }
  bad(spec, text, where);
}

std::string expand_env(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '$' && i + 1 < s.size() && s[i + 1] == '{') {
      const auto close = s.find('}', i + 2);
      if (close != std::string::npos) {
        std::string body = s.substr(i + 2, close - i - 2), fallback;
        if (const auto d = body.find(":-"); d != std::string::npos) {
          fallback = body.substr(d + 2);
          body.resize(d);
        }
        const char* v = std::getenv(body.c_str());
        out += (v && *v) ? std::string(v) : fallback;
        i = close;
        continue;
      }
    }
    out += s[i];
  }
  return out;
}

}  // namespace hf
