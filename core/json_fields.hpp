// A strict reader of the JSON files magnav writes itself (metrics.json and what extends
// it): every field required, of its type, an error naming the file and the JSON path
// ("m.json: /by_kind/curve/rmse_mm: expected a number or null"). Stateless: unlike
// JsonObject (json_reader.hpp), for the files users write, it does not reject keys it was
// not asked for, so a newer writer's extra fields are no error.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace magnav {

class JsonFields {
 public:
  explicit JsonFields(const std::string& source) : source_(source) {}
  const nlohmann::json& at(const nlohmann::json& j, const char* key, const std::string& path) const {
    if (!j.is_object() || !j.contains(key)) fail(path + "/" + key, "missing");
    return j[key];
  }
  double number(const nlohmann::json& j, const char* key, const std::string& path) const {
    const nlohmann::json& v = at(j, key, path);
    if (!v.is_number()) fail(path + "/" + key, "expected a number");
    return v.get<double>();
  }
  std::optional<double> optional_number(const nlohmann::json& j, const char* key, const std::string& path) const {
    const nlohmann::json& v = at(j, key, path);
    if (v.is_null()) return std::nullopt;
    if (!v.is_number()) fail(path + "/" + key, "expected a number or null");
    return v.get<double>();
  }
  std::size_t count(const nlohmann::json& j, const char* key, const std::string& path) const {
    const nlohmann::json& v = at(j, key, path);
    if (!v.is_number_unsigned()) fail(path + "/" + key, "expected a count");
    return v.get<std::size_t>();
  }
  uint64_t unsigned64(const nlohmann::json& j, const char* key, const std::string& path) const {
    const nlohmann::json& v = at(j, key, path);
    if (!v.is_number_unsigned()) fail(path + "/" + key, "expected an unsigned integer");
    return v.get<uint64_t>();
  }
  int integer(const nlohmann::json& j, const char* key, const std::string& path) const {
    const nlohmann::json& v = at(j, key, path);
    if (!v.is_number_integer()) fail(path + "/" + key, "expected an integer");
    return v.get<int>();
  }
  int64_t integer64(const nlohmann::json& v, const std::string& path) const {
    if (!v.is_number_integer()) fail(path, "expected an integer");
    return v.get<int64_t>();
  }
  bool boolean(const nlohmann::json& j, const char* key, const std::string& path) const {
    const nlohmann::json& v = at(j, key, path);
    if (!v.is_boolean()) fail(path + "/" + key, "expected a boolean");
    return v.get<bool>();
  }
  std::string text(const nlohmann::json& j, const char* key, const std::string& path) const {
    const nlohmann::json& v = at(j, key, path);
    if (!v.is_string()) fail(path + "/" + key, "expected a string");
    return v.get<std::string>();
  }
  // A string, or "" for null (a value the document says it has not).
  std::string text_or_null(const nlohmann::json& j, const char* key, const std::string& path) const {
    const nlohmann::json& v = at(j, key, path);
    if (v.is_null()) return "";
    if (!v.is_string()) fail(path + "/" + key, "expected a string or null");
    return v.get<std::string>();
  }
  [[noreturn]] void fail(const std::string& path, const std::string& why) const {
    throw InputError(source_ + ": " + path + ": " + why);
  }

 private:
  const std::string& source_;
};

}  // namespace magnav
