// A declared field: one typed description of a setting a user may give (a scenario's
// `robot.plant.body_mass_kg`, analyze's `lost_threshold_mm`, a track's
// `segment_corner_turn_deg`): its name, unit, bounds, help and where it lives in its
// struct. JSON reading and writing (declared_field_json.hpp), the CLI's options
// (apps/magnav/field_options.hpp), Python's keywords and the tables of docs/options.md are
// all made from the same table, as PX4 makes its parameter files from its metadata. The
// default is the struct's own initialiser: a table never repeats it.
//
// The firmware's parameter table (firmware/params.hpp) stays its own: it must live without
// a heap, and a scenario's "robot.firmware" group hands its keys to it.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>

#include "core/bounds.hpp"

namespace magnav {

// Where a value of type T lives in a Root, for a Root one edits and a Root one reads.
template <class Root, class T>
struct FieldAccess {
  T& (*of)(Root&);
  const T& (*of_const)(const Root&);
};

// A fixed array of numbers whose used length may follow another field (as many Hall
// positions as the geometry has channels).
template <class Root>
struct ArrayAccess {
  std::span<double> (*of)(Root&);
  std::span<const double> (*of_const)(const Root&);
};

template <class Root>
using FieldRef = std::variant<FieldAccess<Root, double>, FieldAccess<Root, std::optional<double>>,
                              FieldAccess<Root, int>, FieldAccess<Root, uint64_t>, FieldAccess<Root, bool>,
                              FieldAccess<Root, std::string>, ArrayAccess<Root>>;

template <class Root>
struct DeclaredField {
  const char* name;  // a dotted path in a file ("robot.plant.body_mass_kg") or an option's name
  const char* unit;  // "mm", "s", "deg", ...; "" for a count, a flag, a ratio or a name
  Bounds bounds;     // numbers; integers have both ends; an array's every element
  const char* help;  // what it means, where its name and unit do not say it
  FieldRef<Root> ref;
};

// FieldAccess from a lambda that reaches the member from either constness of Root:
// field_of<Root>([](auto& r) -> auto& { return r.a.b; }). The lambda is stateless, so it
// is made again inside the two function pointers.
template <class Root, class Reach>
constexpr auto field_of(Reach) {
  using T = std::remove_cvref_t<decltype(Reach{}(std::declval<Root&>()))>;
  return FieldAccess<Root, T>{[](Root& r) -> T& { return Reach{}(r); },
                              [](const Root& r) -> const T& { return Reach{}(r); }};
}
template <class Root, class Reach>
constexpr ArrayAccess<Root> array_of(Reach) {
  return {[](Root& r) -> std::span<double> { return Reach{}(r); },
          [](const Root& r) -> std::span<const double> { return Reach{}(r); }};
}

template <class Root>
const DeclaredField<Root>* find_declared_field(std::span<const DeclaredField<Root>> table, std::string_view name) {
  for (const DeclaredField<Root>& f : table) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

// What kind of value a field holds, for messages and tables.
enum class FieldKind { real, optional_real, integer, unsigned64, boolean, text, real_array };
template <class Root>
FieldKind field_kind(const DeclaredField<Root>& f) {
  return static_cast<FieldKind>(f.ref.index());
}

}  // namespace magnav

// A member of the table's root, for field_of / array_of.
#define MAGNAV_MEMBER(expr) \
  [](auto& r) -> auto& { return r.expr; }
