#include "slosh/framework/schema.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "slosh/framework/error.hpp"

namespace slosh::framework {

std::string join_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string describe_json(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return v.get<bool>() ? "true" : "false";
    case Json::value_t::string: return "the string " + v.dump();
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return "the number " + v.dump();
    case Json::value_t::array: return "an array of " + std::to_string(v.size()) + " element(s)";
    case Json::value_t::object: return "an object";
    default: return v.dump();
  }
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) { best_d = d; best = c; }
  }
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  return best_d <= limit ? best : std::string();
}

Param& Schema::add(Param p) {
  for (const auto& q : params_)
    if (q.name == p.name) throw std::logic_error("schema: parameter declared twice: " + p.name);
  params_.push_back(std::move(p));
  return params_.back();
}

namespace {
// The unit of a parameter without one, "-". Not assigned from the literal: that makes GCC 12 at
// -O3 warn of an overlapping copy inside basic_string that cannot happen (-Wrestrict, GCC bug
// 105329). A function, not a namespace-scope string, since schemas may be built while other
// translation units are initialised.
void set_no_unit(Param& p) {
  p.unit.assign(1, '-');
}
}  // namespace

void Schema::extend(const Schema& other) {
  for (const auto& p : other.params_) add(p);
}

const Param* Schema::find(const std::string& name) const {
  for (const auto& p : params_)
    if (p.name == name) return &p;
  return nullptr;
}

Param& Schema::number(const std::string& name, double def, const std::string& unit,
                      const std::string& doc) {
  Param p; p.name = name; p.kind = ParamKind::number; p.default_value = def; p.unit = unit; p.doc = doc;
  return add(std::move(p));
}
Param& Schema::required_number(const std::string& name, const std::string& unit,
                               const std::string& doc) {
  Param p; p.name = name; p.kind = ParamKind::number; p.required = true; p.unit = unit; p.doc = doc;
  return add(std::move(p));
}
Param& Schema::integer(const std::string& name, long long def, const std::string& doc) {
  Param p; p.name = name; p.kind = ParamKind::integer; p.default_value = def; set_no_unit(p); p.doc = doc;
  return add(std::move(p));
}
Param& Schema::boolean(const std::string& name, bool def, const std::string& doc) {
  Param p; p.name = name; p.kind = ParamKind::boolean; p.default_value = def; set_no_unit(p); p.doc = doc;
  return add(std::move(p));
}
Param& Schema::string(const std::string& name, const std::string& def, const std::string& doc) {
  Param p; p.name = name; p.kind = ParamKind::string; p.default_value = def; set_no_unit(p); p.doc = doc;
  return add(std::move(p));
}
Param& Schema::required_string(const std::string& name, const std::string& doc) {
  Param p; p.name = name; p.kind = ParamKind::string; p.required = true; set_no_unit(p); p.doc = doc;
  return add(std::move(p));
}
Param& Schema::choice(const std::string& name, const std::string& def,
                      std::vector<std::string> choices, const std::string& doc) {
  Param p; p.name = name; p.kind = ParamKind::choice; p.default_value = def; set_no_unit(p); p.doc = doc;
  p.choices = std::move(choices);
  return add(std::move(p));
}
Param& Schema::vector(const std::string& name, std::vector<double> def, const std::string& unit,
                      const std::string& doc) {
  Param p; p.name = name; p.kind = ParamKind::vector; p.length = def.size(); p.default_value = def;
  p.unit = unit; p.doc = doc;
  return add(std::move(p));
}
Param& Schema::required_vector(const std::string& name, std::size_t length,
                               const std::string& unit, const std::string& doc) {
  Param p; p.name = name; p.kind = ParamKind::vector; p.length = length; p.required = true;
  p.unit = unit; p.doc = doc;
  return add(std::move(p));
}
Param& Schema::number_list(const std::string& name, std::vector<double> def,
                           const std::string& unit, const std::string& doc) {
  Param p; p.name = name; p.kind = ParamKind::number_list; p.default_value = def; p.unit = unit; p.doc = doc;
  return add(std::move(p));
}
Param& Schema::string_list(const std::string& name, std::vector<std::string> def,
                           const std::string& doc) {
  Param p; p.name = name; p.kind = ParamKind::string_list; p.default_value = def; set_no_unit(p); p.doc = doc;
  return add(std::move(p));
}
Param& Schema::object(const std::string& name, Schema sub, const std::string& doc) {
  Param p; p.name = name; p.kind = ParamKind::object; p.default_value = Json::object(); p.doc = doc;
  p.element = std::make_shared<const Schema>(std::move(sub));
  return add(std::move(p));
}
Param& Schema::object_list(const std::string& name, Schema element, const std::string& doc) {
  Param p; p.name = name; p.kind = ParamKind::object_list; p.default_value = Json::array(); p.doc = doc;
  p.element = std::make_shared<const Schema>(std::move(element));
  return add(std::move(p));
}
Param& Schema::custom(const std::string& name, Json def, CustomResolver resolver,
                      const std::string& reference, const std::string& doc) {
  Param p; p.name = name; p.kind = ParamKind::custom; p.default_value = std::move(def); p.doc = doc;
  p.resolver = std::move(resolver); p.custom_reference = reference;
  return add(std::move(p));
}

namespace {

std::string range_text(const Param& p) {
  std::ostringstream os;
  auto fmt = [](double v) { std::ostringstream s; s << v; return s.str(); };
  if (p.minimum && p.maximum) {
    os << (p.exclusive_minimum ? "(" : "[") << fmt(*p.minimum) << ", " << fmt(*p.maximum) << "]";
  } else if (p.minimum) {
    os << (p.exclusive_minimum ? "> " : ">= ") << fmt(*p.minimum);
  } else if (p.maximum) {
    os << "<= " << fmt(*p.maximum);
  } else if (p.nonzero) {
    os << "other than 0";
  }
  return os.str();
}

std::string expected_number(const Param& p, const char* what) {
  std::string e = what;
  const std::string r = range_text(p);
  // "a number in [0, 10]" but "a number > 0": only an interval reads with "in".
  if (!r.empty()) e += (p.minimum && p.maximum ? " in " : " ") + r;
  if (!p.unit.empty() && p.unit != "-") e += " (" + p.unit + ")";
  return e;
}

void check_range(const Param& p, double v, const std::string& path, const Json& found) {
  const bool low = p.minimum && (p.exclusive_minimum ? !(v > *p.minimum) : !(v >= *p.minimum));
  const bool high = p.maximum && !(v <= *p.maximum);
  if (!std::isfinite(v) || low || high || (p.nonzero && v == 0.0))
    throw ConfigError(path, expected_number(p, p.kind == ParamKind::integer ? "a whole number"
                                                                            : "a number"),
                      describe_json(found));
}

Json resolve_value(const Param& p, const Json& v, const std::string& path) {
  if (v.is_null()) {
    if (p.nullable) return v;
    throw ConfigError(path, "a value", "null");
  }
  switch (p.kind) {
    case ParamKind::number: {
      if (!v.is_number()) throw ConfigError(path, expected_number(p, "a number"), describe_json(v));
      check_range(p, v.get<double>(), path, v);
      return v.get<double>();
    }
    case ParamKind::integer: {
      const bool whole = v.is_number_integer() ||
                         (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>());
      // Beyond 2^53 a whole number is no longer exact in a double, and beyond 2^63 the cast
      // below would wrap (1e300 became a negative max_steps): such values are rejected.
      constexpr double kLargestExactInteger = 9007199254740992.0;
      if (!whole || !(std::abs(v.get<double>()) <= kLargestExactInteger))
        throw ConfigError(path, expected_number(p, "a whole number"), describe_json(v));
      check_range(p, v.get<double>(), path, v);
      return static_cast<long long>(v.get<double>());
    }
    case ParamKind::boolean:
      if (!v.is_boolean()) throw ConfigError(path, "true or false", describe_json(v));
      return v;
    case ParamKind::string:
      if (!v.is_string()) throw ConfigError(path, "a string", describe_json(v));
      return v;
    case ParamKind::choice: {
      std::string all;
      for (const auto& c : p.choices) all += (all.empty() ? "" : ", ") + ("\"" + c + "\"");
      if (!v.is_string()) throw ConfigError(path, "one of " + all, describe_json(v));
      const auto s = v.get<std::string>();
      if (std::find(p.choices.begin(), p.choices.end(), s) == p.choices.end()) {
        const auto n = nearest(s, p.choices);
        throw ConfigError(path, "one of " + all, describe_json(v),
                          n.empty() ? std::string() : "did you mean \"" + n + "\"?");
      }
      return v;
    }
    case ParamKind::vector:
    case ParamKind::number_list: {
      const std::string what =
          p.kind == ParamKind::vector
              ? "an array of " + std::to_string(p.length) + " numbers"
              : "an array of numbers";
      const std::string exp = expected_number(p, what.c_str());
      if (!v.is_array()) throw ConfigError(path, exp, describe_json(v));
      if (p.kind == ParamKind::vector && v.size() != p.length)
        throw ConfigError(path, exp, describe_json(v));
      if (v.size() < p.min_items)
        throw ConfigError(path, exp + " with at least " + std::to_string(p.min_items) + " values",
                          describe_json(v));
      Json out = Json::array();
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string ip = path + "[" + std::to_string(i) + "]";
        if (!v[i].is_number()) throw ConfigError(ip, expected_number(p, "a number"), describe_json(v[i]));
        check_range(p, v[i].get<double>(), ip, v[i]);
        out.push_back(v[i].get<double>());
      }
      return out;
    }
    case ParamKind::string_list: {
      if (!v.is_array()) throw ConfigError(path, "an array of strings", describe_json(v));
      for (std::size_t i = 0; i < v.size(); ++i)
        if (!v[i].is_string())
          throw ConfigError(path + "[" + std::to_string(i) + "]", "a string", describe_json(v[i]));
      return v;
    }
    case ParamKind::object:
      return p.element->resolve(v, path);  // null handled above (nullable)
    case ParamKind::object_list: {
      if (!v.is_array()) throw ConfigError(path, "an array of objects", describe_json(v));
      if (v.size() < p.min_items)
        throw ConfigError(path, "an array of at least " + std::to_string(p.min_items) + " object(s)",
                          describe_json(v));
      Json out = Json::array();
      for (std::size_t i = 0; i < v.size(); ++i)
        out.push_back(p.element->resolve(v[i], path + "[" + std::to_string(i) + "]"));
      return out;
    }
    case ParamKind::custom:
      return p.resolver(v, path);
  }
  return v;
}

}  // namespace

Json Schema::resolve(const Json& in, const std::string& path) const {
  if (!in.is_object()) throw ConfigError(path, "an object", describe_json(in));
  std::vector<std::string> names;
  for (const auto& p : params_) names.push_back(p.name);
  for (auto it = in.begin(); it != in.end(); ++it) {
    if (find(it.key()) == nullptr) {
      const auto n = nearest(it.key(), names);
      std::string valid;
      for (const auto& k : names) valid += (valid.empty() ? "" : ", ") + k;
      throw ConfigError(join_path(path, it.key()), "a known key",
                        "the unknown key \"" + it.key() + "\"",
                        n.empty() ? "valid keys here: " + valid : "did you mean \"" + n + "\"?");
    }
  }
  Json out = Json::object();
  for (const auto& p : params_) {
    const std::string ppath = join_path(path, p.name);
    if (in.contains(p.name)) {
      out[p.name] = resolve_value(p, in.at(p.name), ppath);
    } else if (p.required) {
      std::string what = p.doc;
      throw ConfigError(ppath, "a value (required: " + what + ")", "nothing");
    } else if (p.kind == ParamKind::object && !p.nullable) {
      out[p.name] = p.element->resolve(Json::object(), ppath);
    } else if (p.kind == ParamKind::custom && !p.default_value.is_null()) {
      out[p.name] = p.resolver(p.default_value, ppath);
    } else {
      out[p.name] = p.default_value;
    }
  }
  return out;
}

namespace {
std::string kind_text(const Param& p) {
  switch (p.kind) {
    case ParamKind::number: return "number";
    case ParamKind::integer: return "integer";
    case ParamKind::boolean: return "boolean";
    case ParamKind::string: return "string";
    case ParamKind::choice: return "choice";
    case ParamKind::vector: return "number[" + std::to_string(p.length) + "]";
    case ParamKind::number_list: return "number[]";
    case ParamKind::string_list: return "string[]";
    case ParamKind::object: return "object";
    case ParamKind::object_list: return "object[]";
    case ParamKind::custom: return "object[]";
  }
  return "?";
}
std::string escape_md(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else out += c;
  }
  return out;
}
}  // namespace

void Schema::write_reference(std::ostream& os, const std::string& prefix) const {
  for (const auto& p : params_) {
    const std::string key = join_path(prefix, p.name);
    std::string def;
    if (p.required) def = "**required**";
    else if (p.kind == ParamKind::object || p.kind == ParamKind::object_list) def = "";
    else if (p.default_value.is_null()) def = "unset";
    else def = "`" + p.default_value.dump() + "`";
    std::string allowed = range_text(p);
    if (p.kind == ParamKind::choice) {
      allowed.clear();
      for (const auto& c : p.choices) allowed += (allowed.empty() ? "" : ", ") + ("`" + c + "`");
    }
    if (p.min_items > 0) allowed += (allowed.empty() ? "" : "; ") + std::string(">= ") +
                                    std::to_string(p.min_items) + " items";
    os << "| `" << key << "` | " << kind_text(p) << " | " << def << " | " << escape_md(allowed)
       << " | " << (p.unit.empty() ? "" : p.unit) << " | " << escape_md(p.doc) << " |\n";
    if (p.kind == ParamKind::object) p.element->write_reference(os, key);
    if (p.kind == ParamKind::object_list) p.element->write_reference(os, key + "[]");
    if (p.kind == ParamKind::custom && !p.custom_reference.empty())
      os << "| `" << key << ".*` | | | | | " << escape_md(p.custom_reference) << " |\n";
  }
}

}  // namespace slosh::framework
