#pragma once
// The configuration schema, declared once in code (style.md): every parameter's type, default,
// allowed range, unit and a one-line description. The same declaration validates a case,
// fills in defaults for the resolved configuration and prints the parameter reference.
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace slosh::framework {

using Json = nlohmann::json;

class Schema;

/// Resolves one JSON value whose shape depends on its content (for example a module block,
/// whose parameters depend on its `type`). Throws ConfigError.
using CustomResolver = std::function<Json(const Json& value, const std::string& path)>;

enum class ParamKind {
  number,       ///< a real number
  integer,      ///< a whole number
  boolean,      ///< true or false
  string,       ///< free text
  choice,       ///< one of a fixed set of strings
  vector,       ///< a fixed-length array of numbers (a point, a direction)
  number_list,  ///< an array of numbers of any length
  string_list,  ///< an array of strings
  object,       ///< a nested block with its own schema
  object_list,  ///< an array of blocks sharing one schema
  custom        ///< resolved by a callback (polymorphic blocks)
};

/// One parameter. Built through Schema's adders; the setters chain.
struct Param {
  std::string name;
  ParamKind kind = ParamKind::number;
  Json default_value;          ///< null together with required=false means "optional, absent"
  bool required = false;
  bool nullable = false;       ///< null is an accepted value ("not set")
  std::optional<double> minimum, maximum;
  bool exclusive_minimum = false;
  bool nonzero = false;        ///< number: any finite value but 0 (a factor whose sign may flip)
  std::string unit;            ///< SI unit, or "-" for dimensionless
  std::string doc;
  std::vector<std::string> choices;
  std::size_t length = 0;      ///< vector: the fixed number of components
  std::size_t min_items = 0;   ///< lists: the fewest elements allowed
  std::shared_ptr<const Schema> element;  ///< object / object_list schema
  CustomResolver resolver;                ///< custom
  std::string custom_reference;           ///< custom: what to print in the reference

  Param& range(double lo, double hi) { minimum = lo; maximum = hi; return *this; }
  Param& at_least(double lo) { minimum = lo; exclusive_minimum = false; return *this; }
  Param& positive() { minimum = 0.0; exclusive_minimum = true; return *this; }
  Param& at_most(double hi) { maximum = hi; return *this; }
  Param& not_zero() { nonzero = true; return *this; }
  Param& items(std::size_t n) { min_items = n; return *this; }
  Param& optional() { required = false; nullable = true; default_value = nullptr; return *this; }
};

class Schema {
 public:
  explicit Schema(std::string doc = {}) : doc_(std::move(doc)) {}

  Param& number(const std::string& name, double def, const std::string& unit,
                const std::string& doc);
  Param& required_number(const std::string& name, const std::string& unit, const std::string& doc);
  Param& integer(const std::string& name, long long def, const std::string& doc);
  Param& boolean(const std::string& name, bool def, const std::string& doc);
  Param& string(const std::string& name, const std::string& def, const std::string& doc);
  Param& required_string(const std::string& name, const std::string& doc);
  Param& choice(const std::string& name, const std::string& def, std::vector<std::string> choices,
                const std::string& doc);
  Param& vector(const std::string& name, std::vector<double> def, const std::string& unit,
                const std::string& doc);
  Param& required_vector(const std::string& name, std::size_t length, const std::string& unit,
                         const std::string& doc);
  Param& number_list(const std::string& name, std::vector<double> def, const std::string& unit,
                     const std::string& doc);
  Param& string_list(const std::string& name, std::vector<std::string> def,
                     const std::string& doc);
  Param& object(const std::string& name, Schema sub, const std::string& doc);
  Param& object_list(const std::string& name, Schema element, const std::string& doc);
  Param& custom(const std::string& name, Json def, CustomResolver resolver,
                const std::string& reference, const std::string& doc);

  /// Validates `in` (a JSON object) at `path` and returns it with every default filled in.
  /// Rejects unknown keys (suggesting the nearest valid one), wrong types and out-of-range
  /// values with a ConfigError naming the JSON path.
  [[nodiscard]] Json resolve(const Json& in, const std::string& path) const;

  /// Markdown reference: one table row per parameter, nested blocks flattened with dotted paths.
  void write_reference(std::ostream& os, const std::string& prefix) const;

  [[nodiscard]] const std::deque<Param>& params() const noexcept { return params_; }
  [[nodiscard]] const Param* find(const std::string& name) const;
  [[nodiscard]] const std::string& doc() const noexcept { return doc_; }
  /// Merge another schema's parameters into this one (module base keys + type keys).
  void extend(const Schema& other);

 private:
  Param& add(Param p);
  std::string doc_;
  std::deque<Param> params_;  // deque: references returned by the adders stay valid
};

/// Human-readable description of a JSON value for error messages ("the string \"abc\"").
std::string describe_json(const Json& v);
/// Edit distance, used for "did you mean" hints.
std::size_t edit_distance(const std::string& a, const std::string& b);
/// The nearest candidate to `word`, or empty when nothing is close.
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);
/// "a.b" + "c" -> "a.b.c"; "" + "c" -> "c".
std::string join_path(const std::string& path, const std::string& key);

}  // namespace slosh::framework
