#include "firmware/params_json.hpp"

#include <cstring>

#include "core/error.hpp"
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

// The JSON value at "group.key" (or "key"), or nullptr.
const nlohmann::json* lookup(const nlohmann::json& j, const std::string& path) {
  const nlohmann::json* v = &j;
  std::size_t start = 0;
  while (true) {
    std::size_t dot = path.find('.', start);
    std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!v->is_object() || !v->contains(key)) return nullptr;
    v = &(*v)[key];
    if (dot == std::string::npos) return v;
    start = dot + 1;
  }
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
        if (!jt.key().starts_with('_') && !find_spec(it.key() + "." + jt.key())) fail(it.key() + "/" + jt.key(), "unknown key");
      }
    } else if (!find_spec(it.key())) {
      fail(it.key(), "unknown key");
    }
  }
  std::size_t n = 0;
  const ParamSpec* table = param_table(&n);
  for (std::size_t i = 0; i < n; ++i) {
    const ParamSpec& s = table[i];
    const nlohmann::json* v = lookup(j, s.path);
    if (!v) continue;
    std::string at = s.path;
    for (char& c : at) c = c == '.' ? '/' : c;
    const Bounds bounds{.ge = s.min, .le = s.max};
    switch (s.type) {
      case ParamType::real:
        if (!v->is_number()) fail(at, "expected a number (" + std::string(s.unit) + ")");
        if (auto why = bounds_violation(v->get<double>(), bounds); !why.empty()) fail(at, why + " " + s.unit);
        *s.real(p) = v->get<float>();
        break;
      case ParamType::integer:
        if (!v->is_number_integer()) fail(at, "expected an integer");
        if (auto why = bounds_violation(v->get<double>(), bounds); !why.empty()) fail(at, why);
        *s.integer(p) = v->get<int32_t>();
        break;
      case ParamType::choice: {
        auto names = split_choices(s.choices);
        if (!v->is_string()) fail(at, "expected one of " + std::string(s.choices));
        int32_t k = 0;
        while (k < static_cast<int32_t>(names.size()) && names[k] != v->get<std::string>()) ++k;
        if (k == static_cast<int32_t>(names.size())) fail(at, "must be one of " + std::string(s.choices) + " (got " + v->dump() + ")");
        *s.integer(p) = k;
        break;
      }
      case ParamType::real_array: {
        const int32_t len = s.length(p);
        if (!v->is_array() || static_cast<int32_t>(v->size()) != len) {
          fail(at, "expected an array of " + std::to_string(len) + " numbers (" + s.unit + ")");
        }
        for (int32_t k = 0; k < len; ++k) {
          const auto& e = (*v)[static_cast<std::size_t>(k)];
          if (!e.is_number()) fail(at + "/" + std::to_string(k), "expected a number");
          if (auto why = bounds_violation(e.get<double>(), bounds); !why.empty()) fail(at + "/" + std::to_string(k), why);
          s.real(p)[k] = e.get<float>();
        }
        break;
      }
    }
  }
  char why[160];
  if (!validate_params(p, why, sizeof why)) throw InputError(source + ": " + path + ": " + why);
  return p;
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
      case ParamType::real: v = *s.real(p); break;
      case ParamType::integer: v = *s.integer(p); break;
      case ParamType::choice: v = split_choices(s.choices)[static_cast<std::size_t>(*s.integer(p))]; break;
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
