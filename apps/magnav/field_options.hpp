// Declared fields (core/declared_field.hpp) as a command's options: --NAME with '-' for
// '_', the help with its unit, numbers checked against the field's bounds in the bounds'
// own words (as a JSON file and Python are told: "must be > 0 (got -1)"), the default shown
// where it is a finite number.
#pragma once

#include <span>
#include <string>
#include <type_traits>
#include <utility>

#include <CLI/CLI.hpp>

#include "core/declared_field.hpp"

namespace magnav::cli {

// "--lost-threshold-mm" for "lost_threshold_mm".
std::string flag_of(const char* declared_name);
// A check of a number's text against bounds (none where the bounds are open).
void check_bounds(CLI::Option& option, const Bounds& bounds);
// "NEW=OLD" (--rename) -> {NEW, OLD}; throws InputError naming --rename.
std::pair<std::string, std::string> parse_rename(const std::string& text);
// The help line: the field's help, its unit where the name does not end in it.
std::string option_help(const char* help, const char* unit, const char* name);

template <class Root>
void add_field_options(CLI::App& cmd, std::span<const DeclaredField<Root>> table, Root& into) {
  for (const DeclaredField<Root>& f : table) {
    const std::string flag = flag_of(f.name), help = option_help(f.help, f.unit, f.name);
    std::visit(
        [&](const auto& access) {
          using A = std::remove_cvref_t<decltype(access)>;
          if constexpr (std::is_same_v<A, FieldAccess<Root, bool>>) {
            cmd.add_flag(flag, access.of(into), help);
          } else if constexpr (std::is_same_v<A, FieldAccess<Root, std::optional<double>>>) {
            std::optional<double>& value = access.of(into);
            check_bounds(*cmd.add_option_function<double>(
                             flag, [&value](double v) { value = v; }, help),
                         f.bounds);
          } else if constexpr (std::is_same_v<A, FieldAccess<Root, double>>) {
            double& value = access.of(into);
            CLI::Option* o = cmd.add_option(flag, value, help);
            check_bounds(*o, f.bounds);
            if (std::isfinite(value)) o->capture_default_str();
          } else if constexpr (std::is_same_v<A, FieldAccess<Root, int>> ||
                               std::is_same_v<A, FieldAccess<Root, uint64_t>>) {
            CLI::Option* o = cmd.add_option(flag, access.of(into), help);
            check_bounds(*o, f.bounds);
          } else if constexpr (std::is_same_v<A, FieldAccess<Root, std::string>>) {
            cmd.add_option(flag, access.of(into), help);
          } else {
            static_assert(std::is_same_v<A, ArrayAccess<Root>>);
            // No option takes an array; a table with one is for files.
            throw std::logic_error(std::string(f.name) + ": an array is no command-line option");
          }
        },
        f.ref);
  }
}

}  // namespace magnav::cli
