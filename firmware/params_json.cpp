#include "firmware/params_json.hpp"

#include <cstring>
#include <optional>
#include <string_view>

#include "core/error.hpp"
#include "core/json_path.hpp"
#include "core/json_reader.hpp"

namespace magnav::fw {

namespace {

const ParamSpec* find_spec(const std::string& path) {
  std::size_t n = 0;
  const ParamSpec* t = param_table(&n);
  for (std::size_t i = 0; i < n; ++i) {
    if (path == t[i].path) return &t[i];
  }
  return nullptr;
}

std::vector<std::string> split_choices(const char* names) {
  std::vector<std::string> out(1);
  for (const char* c = names; *c; ++c) {
    if (*c == '|') {
      out.emplace_back();
    } else {
      out.back() += *c;
    }
  }
  return out;
}

// Reads one parameter's JSON value into `p`. On failure returns where inside the value
// ("" for the value itself, "/2" for an array element) and why.
struct ParamError {
  std::string at;
  std::string why;
};

std::optional<ParamError> apply_param(FirmwareParams& p, const ParamSpec& s, const nlohmann::json& v) {
  const Bounds bounds{.ge = s.min, .le = s.max};
  switch (s.type) {
    case ParamType::real:
      if (!v.is_number()) return ParamError{"", "expected a number (" + std::string(s.unit) + ")"};
      if (auto why = bounds_violation(v.get<double>(), bounds); !why.empty()) return ParamError{"", why + " " + s.unit};
      *s.real(p) = v.get<float>();
      return std::nullopt;
    case ParamType::integer:
      if (!v.is_number_integer()) return ParamError{"", "expected an integer"};
      if (auto why = bounds_violation(v.get<double>(), bounds); !why.empty()) return ParamError{"", why};
      *s.integer(p) = v.get<int32_t>();
      return std::nullopt;
    case ParamType::choice: {
      auto names = split_choices(s.choices);
      if (!v.is_string()) return ParamError{"", "expected one of " + std::string(s.choices)};
      int32_t k = 0;
      while (k < static_cast<int32_t>(names.size()) && names[k] != v.get<std::string>()) ++k;
      if (k == static_cast<int32_t>(names.size())) {
        return ParamError{"", "must be one of " + std::string(s.choices) + " (got " + v.dump() + ")"};
      }
      *s.integer(p) = k;
      return std::nullopt;
    }
    case ParamType::real_array: {
      const int32_t len = s.length(p);
      if (!v.is_array() || static_cast<int32_t>(v.size()) != len) {
        return ParamError{"", "expected an array of " + std::to_string(len) + " numbers (" + s.unit + ")"};
      }
      for (int32_t k = 0; k < len; ++k) {
        const auto& e = v[static_cast<std::size_t>(k)];
        if (!e.is_number()) return ParamError{"/" + std::to_string(k), "expected a number"};
        if (auto why = bounds_violation(e.get<double>(), bounds); !why.empty())
          return ParamError{"/" + std::to_string(k), why};
        s.real(p)[k] = e.get<float>();
      }
      return std::nullopt;
    }
  }
  return std::nullopt;
}

bool is_group(const std::string& path) {
  std::size_t n = 0;
  const ParamSpec* t = param_table(&n);
  for (std::size_t i = 0; i < n; ++i) {
    if (std::string_view(t[i].path).starts_with(path + ".")) return true;
  }
  return false;
}

void set_leaves(FirmwareParams& p, const std::string& path, const nlohmann::json& value, const std::string& source,
                const std::string& json_path) {
  const auto fail = [&](const std::string& at, const std::string& why) {
    throw InputError(source + ": " + (at.empty() ? "" : at + ": ") + why);
  };
  if (const ParamSpec* spec = find_spec(path)) {
    if (auto e = apply_param(p, *spec, value)) fail(json_path + e->at, e->why);
    return;
  }
  if (!is_group(path)) fail(json_path, "unknown key");
  if (!value.is_object()) fail(json_path, "expected an object (a group of parameters)");
  // Scalars first: an array's length may follow a count set beside it (hall.channels).
  for (bool arrays : {false, true}) {
    for (auto it = value.begin(); it != value.end(); ++it) {
      if (it.key().starts_with('_') || it.value().is_array() != arrays) continue;
      set_leaves(p, path + "." + it.key(), it.value(), source, json_path + "/" + it.key());
    }
  }
}

}  // namespace

FirmwareParams firmware_params_from_json(const nlohmann::json& j, const std::string& source, const std::string& path,
                                         FirmwareParams p) {
  auto fail = [&](const std::string& at, const std::string& why) -> void {
    throw InputError(source + ": " + path + "/" + at + ": " + why);
  };
  if (!j.is_object()) throw InputError(source + ": " + path + ": expected an object");
  // Unknown keys first: a typo should not be reported as a missing default.
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key().starts_with('_')) continue;
    if (it.value().is_object()) {
      for (auto jt = it.value().begin(); jt != it.value().end(); ++jt) {
        if (!jt.key().starts_with('_') && !find_spec(it.key() + "." + jt.key()))
          fail(it.key() + "/" + jt.key(), "unknown key");
      }
    } else if (!find_spec(it.key())) {
      fail(it.key(), "unknown key");
    }
  }
  std::size_t n = 0;
  const ParamSpec* table = param_table(&n);
  for (std::size_t i = 0; i < n; ++i) {
    const ParamSpec& s = table[i];
    const nlohmann::json* v = json_at(j, s.path);
    if (!v) continue;
    std::string at = s.path;
    for (char& c : at) c = c == '.' ? '/' : c;
    if (auto e = apply_param(p, s, *v)) fail(at + e->at, e->why);
  }
  char why[160];
  if (!validate_params(p, why, sizeof why)) throw InputError(source + ": " + path + ": " + why);
  return p;
}

void set_firmware_param(FirmwareParams& p, const std::string& path, const nlohmann::json& value,
                        const std::string& source, const std::string& json_path) {
  FirmwareParams next = p;
  set_leaves(next, path, value, source, json_path);
  char why[160];
  if (!validate_params(next, why, sizeof why)) {
    throw InputError(source + ": " + (json_path.empty() ? "" : json_path + ": ") + why);
  }
  p = next;
}

nlohmann::json firmware_params_to_json(const FirmwareParams& params) {
  FirmwareParams p = params;
  nlohmann::json out = nlohmann::json::object();
  std::size_t n = 0;
  const ParamSpec* table = param_table(&n);
  for (std::size_t i = 0; i < n; ++i) {
    const ParamSpec& s = table[i];
    nlohmann::json v;
    switch (s.type) {
      case ParamType::real:
        v = *s.real(p);
        break;
      case ParamType::integer:
        v = *s.integer(p);
        break;
      case ParamType::choice:
        v = split_choices(s.choices)[static_cast<std::size_t>(*s.integer(p))];
        break;
      case ParamType::real_array:
        v = nlohmann::json::array();
        for (int32_t k = 0; k < s.length(p); ++k) v.push_back(s.real(p)[k]);
        break;
    }
    out[s.path] = {{"value", v}, {"unit", s.unit}, {"min", s.min}, {"max", s.max}};
  }
  return out;
}

}  // namespace magnav::fw
