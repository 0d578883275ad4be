// A declared field (declared_field.hpp) to and from JSON, and a table of them as the
// Markdown of docs/options.md. Reading validates as every magnav file reader does: the
// type, the bounds, an array's length; the caller puts its file and path in front of the
// error ("scenario.json: /robot/plant/body_mass_kg: must be > 0 (got -1)").
#pragma once

#include <algorithm>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/declared_field.hpp"
#include "core/json_reader.hpp"

namespace magnav {

// Why a value was not taken: `at` is "" for the value itself, "/3" for an array's element.
struct FieldError {
  std::string at;
  std::string why;
};

namespace detail {

inline std::optional<FieldError> read_number(const nlohmann::json& v, const Bounds& b, double& out) {
  if (!v.is_number()) return FieldError{"", "expected a number, got " + json_type_name(v)};
  const double d = v.get<double>();
  if (std::string why = bounds_violation(d, b); !why.empty()) return FieldError{"", why};
  out = d;
  return std::nullopt;
}

template <class Int>
std::optional<FieldError> read_integer(const nlohmann::json& v, const Bounds& b, Int& out) {
  if (!v.is_number_integer()) return FieldError{"", "expected an integer, got " + json_type_name(v)};
  const long long i = v.get<long long>(), lo = static_cast<long long>(b.ge.value_or(0.0)),
                  hi = static_cast<long long>(b.le.value_or(9007199254740992.0));
  if (i < lo || i > hi) {
    return FieldError{
        "", "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " + std::to_string(i) + ")"};
  }
  out = static_cast<Int>(i);
  return std::nullopt;
}

}  // namespace detail

// Sets the field of `root` from a JSON value (null unsets an optional); on a wrong value
// leaves it as it was and says why.
template <class Root>
std::optional<FieldError> set_field_json(Root& root, const DeclaredField<Root>& f, const nlohmann::json& v) {
  return std::visit(
      [&](const auto& access) -> std::optional<FieldError> {
        using A = std::remove_cvref_t<decltype(access)>;
        if constexpr (std::is_same_v<A, FieldAccess<Root, double>>) {
          return detail::read_number(v, f.bounds, access.of(root));
        } else if constexpr (std::is_same_v<A, FieldAccess<Root, std::optional<double>>>) {
          if (v.is_null()) {  // unset, as field_json writes it
            access.of(root).reset();
            return std::nullopt;
          }
          double d = 0.0;
          if (auto e = detail::read_number(v, f.bounds, d)) return e;
          access.of(root) = d;
          return std::nullopt;
        } else if constexpr (std::is_same_v<A, FieldAccess<Root, int>> ||
                             std::is_same_v<A, FieldAccess<Root, uint64_t>>) {
          return detail::read_integer(v, f.bounds, access.of(root));
        } else if constexpr (std::is_same_v<A, FieldAccess<Root, bool>>) {
          if (!v.is_boolean()) return FieldError{"", "expected a boolean, got " + json_type_name(v)};
          access.of(root) = v.get<bool>();
          return std::nullopt;
        } else if constexpr (std::is_same_v<A, FieldAccess<Root, std::string>>) {
          if (!v.is_string()) return FieldError{"", "expected a string, got " + json_type_name(v)};
          access.of(root) = v.get<std::string>();
          return std::nullopt;
        } else {
          const std::span<double> out = access.of(root);
          if (!v.is_array()) return FieldError{"", "expected an array, got " + json_type_name(v)};
          if (v.size() != out.size()) {
            return FieldError{"", "expected " + std::to_string(out.size()) + " values (" + f.unit + ")"};
          }
          std::vector<double> values(out.size());
          for (std::size_t i = 0; i < out.size(); ++i) {
            if (auto e = detail::read_number(v[i], f.bounds, values[i]))
              return FieldError{"/" + std::to_string(i), e->why};
          }
          std::copy(values.begin(), values.end(), out.begin());
          return std::nullopt;
        }
      },
      f.ref);
}

// The field's value as JSON (null for an optional not set).
template <class Root>
nlohmann::json field_json(const Root& root, const DeclaredField<Root>& f) {
  return std::visit(
      [&](const auto& access) -> nlohmann::json {
        using A = std::remove_cvref_t<decltype(access)>;
        if constexpr (std::is_same_v<A, ArrayAccess<Root>>) {
          nlohmann::json a = nlohmann::json::array();
          for (double d : access.of_const(root)) a.push_back(d);
          return a;
        } else if constexpr (std::is_same_v<A, FieldAccess<Root, std::optional<double>>>) {
          const std::optional<double>& d = access.of_const(root);
          return d ? nlohmann::json(*d) : nlohmann::json(nullptr);
        } else {
          return access.of_const(root);
        }
      },
      f.ref);
}

// How docs/options.md names a field: as it is written in a file, on the command line or in
// Python.
enum class FieldSpelling { file, cli, python };

// A table of fields as Markdown: name, unit, range, default (the value in a Root made with
// its initialisers; "none" for one unset or not finite, such as "no end time") and help.
std::string fields_markdown(const std::vector<std::vector<std::string>>& rows);
// A number with every digit it needs and no more (40, 0.3, 1073741824).
std::string exact_number_text(double v);
// A default as the table shows it: a number's every digit, text bare, "none" for unset.
std::string default_text(const nlohmann::json& value);
template <class Root>
std::string declared_fields_markdown(std::span<const DeclaredField<Root>> table, FieldSpelling spelling,
                                     const Root& defaults = Root{}) {
  std::vector<std::vector<std::string>> rows;
  for (const DeclaredField<Root>& f : table) {
    std::string name = f.name;
    if (spelling == FieldSpelling::cli) {
      std::replace(name.begin(), name.end(), '_', '-');
      name = "--" + name;
    } else if (spelling == FieldSpelling::python) {
      name += "=";
    }
    const FieldKind kind = field_kind(f);
    const bool numeric = kind != FieldKind::boolean && kind != FieldKind::text;
    rows.push_back({"`" + name + "`", f.unit, numeric ? bounds_text(f.bounds, exact_number_text) : "",
                    default_text(field_json(defaults, f)), f.help});
  }
  return fields_markdown(rows);
}

}  // namespace magnav
