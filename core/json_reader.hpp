// Validating access to JSON input files. Every read names what it expects; anything
// wrong (unknown key, wrong type, missing key, value out of range, non-finite number)
// becomes an InputError of one line: "FILE: /json/path: what is wrong".
#pragma once

#include <cstddef>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/bounds.hpp"
#include "core/json_parse.hpp"  // the documents it reads

namespace magnav {

class JsonArray;

// A view of one JSON object with its path in the document. Call finish() once all keys
// are read: a key nobody asked for is reported as unknown (a likely typo). Keys that
// start with '_' are comments and never reported.
class JsonObject {
 public:
  JsonObject(const nlohmann::json& value, std::string source, std::string path);

  bool has(std::string_view key) const;
  // Every key of the object, in order, each marked read (an object of free-form entries).
  std::vector<std::pair<std::string, const nlohmann::json*>> entries();
  // The value at `key`, marked read, for a reader that checks it itself (a declared field).
  const nlohmann::json& value(std::string_view key);
  double number(std::string_view key, const Bounds& bounds = {});
  std::optional<double> optional_number(std::string_view key, const Bounds& bounds = {});
  double number_or(std::string_view key, double fallback, const Bounds& bounds = {});
  long long integer(std::string_view key, long long min, long long max);
  std::string string(std::string_view key);
  std::optional<std::string> optional_string(std::string_view key);
  std::string choice(std::string_view key, std::initializer_list<std::string_view> allowed);
  bool boolean_or(std::string_view key, bool fallback);
  JsonObject object(std::string_view key);
  std::optional<JsonObject> optional_object(std::string_view key);
  JsonArray array(std::string_view key);
  std::optional<JsonArray> optional_array(std::string_view key);

  // Throws on the first key not read; returns normally when all were read.
  void finish() const;

  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  [[noreturn]] void fail_here(const std::string& message) const;
  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }

 private:
  const nlohmann::json& get(std::string_view key) const;
  std::string key_path(std::string_view key) const;

  const nlohmann::json* value_;
  std::string source_;
  std::string path_;
  std::set<std::string, std::less<>> read_;
};

class JsonArray {
 public:
  JsonArray(const nlohmann::json& value, std::string source, std::string path);
  std::size_t size() const { return value_->size(); }
  JsonObject object(std::size_t i) const;
  JsonArray array(std::size_t i) const;
  double number(std::size_t i, const Bounds& bounds = {}) const;
  std::string string(std::size_t i) const;
  const std::string& path() const { return path_; }
  [[noreturn]] void fail_here(const std::string& message) const;

 private:
  const nlohmann::json* value_;
  std::string source_;
  std::string path_;
};

// "a number", "a string", "a boolean", "an array", "an object", "null": for messages.
std::string json_type_name(const nlohmann::json& v);

// Checks a number against bounds; returns an empty string when it holds, else why not.
std::string bounds_violation(double v, const Bounds& bounds);
// The bounds as a reader of a command's help takes them: "> 0", ">= 0", "0 to 180".
std::string bounds_text(const Bounds& bounds);
// The same with the numbers written by `number` (every digit, for a table of fields).
std::string bounds_text(const Bounds& bounds, std::string (*number)(double));

}  // namespace magnav
