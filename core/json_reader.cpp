#include "core/json_reader.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"

namespace magnav {

std::string json_type_name(const nlohmann::json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}

std::string bounds_violation(double v, const Bounds& b) {
  if (!std::isfinite(v)) return "must be a finite number";
  if (b.gt && !(v > *b.gt)) return "must be > " + number_text(*b.gt) + " (got " + number_text(v) + ")";
  if (b.ge && !(v >= *b.ge)) return "must be >= " + number_text(*b.ge) + " (got " + number_text(v) + ")";
  if (b.lt && !(v < *b.lt)) return "must be < " + number_text(*b.lt) + " (got " + number_text(v) + ")";
  if (b.le && !(v <= *b.le)) return "must be <= " + number_text(*b.le) + " (got " + number_text(v) + ")";
  return {};
}

std::string bounds_text(const Bounds& b) { return bounds_text(b, number_text); }

std::string bounds_text(const Bounds& b, std::string (*number)(double)) {
  const auto lower = b.gt ? "> " + number(*b.gt) : b.ge ? ">= " + number(*b.ge) : std::string();
  const auto upper = b.lt ? "< " + number(*b.lt) : b.le ? "<= " + number(*b.le) : std::string();
  if (b.ge && b.le) return number(*b.ge) + " to " + number(*b.le);
  if (lower.empty() || upper.empty()) return lower + upper;
  return lower + " and " + upper;
}

JsonObject::JsonObject(const nlohmann::json& value, std::string source, std::string path)
    : value_(&value), source_(std::move(source)), path_(std::move(path)) {
  if (!value.is_object()) fail_here("expected an object, got " + json_type_name(value));
}

void JsonObject::fail_here(const std::string& message) const {
  throw InputError(source_ + ": " + (path_.empty() ? "/" : path_) + ": " + message);
}

void JsonObject::fail(std::string_view key, const std::string& message) const {
  throw InputError(source_ + ": " + key_path(key) + ": " + message);
}

std::string JsonObject::key_path(std::string_view key) const { return path_ + "/" + std::string(key); }

bool JsonObject::has(std::string_view key) const { return value_->contains(key); }

const nlohmann::json& JsonObject::get(std::string_view key) const {
  auto it = value_->find(key);
  if (it == value_->end()) fail(key, "missing required key");
  return *it;
}

const nlohmann::json& JsonObject::value(std::string_view key) {
  read_.emplace(key);
  return get(key);
}

double JsonObject::number(std::string_view key, const Bounds& bounds) {
  read_.emplace(key);
  const auto& v = get(key);
  if (!v.is_number()) fail(key, "expected a number, got " + json_type_name(v));
  double d = v.get<double>();
  if (auto why = bounds_violation(d, bounds); !why.empty()) fail(key, why);
  return d;
}

std::optional<double> JsonObject::optional_number(std::string_view key, const Bounds& bounds) {
  if (!has(key)) return std::nullopt;
  return number(key, bounds);
}

double JsonObject::number_or(std::string_view key, double fallback, const Bounds& bounds) {
  return optional_number(key, bounds).value_or(fallback);
}

long long JsonObject::integer(std::string_view key, long long min, long long max) {
  read_.emplace(key);
  const auto& v = get(key);
  if (!v.is_number_integer()) fail(key, "expected an integer, got " + json_type_name(v));
  long long i = v.get<long long>();
  if (i < min || i > max) {
    fail(key, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "] (got " + std::to_string(i) + ")");
  }
  return i;
}

std::vector<std::pair<std::string, const nlohmann::json*>> JsonObject::entries() {
  std::vector<std::pair<std::string, const nlohmann::json*>> out;
  for (auto it = value_->begin(); it != value_->end(); ++it) {
    read_.emplace(it.key());
    if (!it.key().empty() && it.key()[0] == '_') continue;
    out.emplace_back(it.key(), &it.value());
  }
  return out;
}

std::string JsonObject::string(std::string_view key) {
  read_.emplace(key);
  const auto& v = get(key);
  if (!v.is_string()) fail(key, "expected a string, got " + json_type_name(v));
  return v.get<std::string>();
}

std::optional<std::string> JsonObject::optional_string(std::string_view key) {
  if (!has(key)) return std::nullopt;
  return string(key);
}

std::string JsonObject::choice(std::string_view key, std::initializer_list<std::string_view> allowed) {
  std::string s = string(key);
  std::string list;
  for (auto a : allowed) {
    if (s == a) return s;
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  fail(key, "must be one of " + list + " (got \"" + s + "\")");
}

bool JsonObject::boolean_or(std::string_view key, bool fallback) {
  if (!has(key)) return fallback;
  read_.emplace(key);
  const auto& v = get(key);
  if (!v.is_boolean()) fail(key, "expected a boolean, got " + json_type_name(v));
  return v.get<bool>();
}

JsonObject JsonObject::object(std::string_view key) {
  read_.emplace(key);
  return JsonObject(get(key), source_, key_path(key));
}

std::optional<JsonObject> JsonObject::optional_object(std::string_view key) {
  if (!has(key)) return std::nullopt;
  return object(key);
}

JsonArray JsonObject::array(std::string_view key) {
  read_.emplace(key);
  return JsonArray(get(key), source_, key_path(key));
}

std::optional<JsonArray> JsonObject::optional_array(std::string_view key) {
  if (!has(key)) return std::nullopt;
  return array(key);
}

void JsonObject::finish() const {
  for (auto it = value_->begin(); it != value_->end(); ++it) {
    // Keys starting with '_' are comments (units, sources), free for people to add.
    if (!read_.contains(it.key()) && !it.key().starts_with('_')) fail(it.key(), "unknown key");
  }
}

JsonArray::JsonArray(const nlohmann::json& value, std::string source, std::string path)
    : value_(&value), source_(std::move(source)), path_(std::move(path)) {
  if (!value.is_array()) fail_here("expected an array, got " + json_type_name(value));
}

void JsonArray::fail_here(const std::string& message) const {
  throw InputError(source_ + ": " + path_ + ": " + message);
}

JsonObject JsonArray::object(std::size_t i) const {
  return JsonObject((*value_)[i], source_, path_ + "/" + std::to_string(i));
}

JsonArray JsonArray::array(std::size_t i) const {
  return JsonArray((*value_)[i], source_, path_ + "/" + std::to_string(i));
}

double JsonArray::number(std::size_t i, const Bounds& bounds) const {
  const auto& v = (*value_)[i];
  std::string p = path_ + "/" + std::to_string(i);
  if (!v.is_number()) throw InputError(source_ + ": " + p + ": expected a number, got " + json_type_name(v));
  double d = v.get<double>();
  if (auto why = bounds_violation(d, bounds); !why.empty()) throw InputError(source_ + ": " + p + ": " + why);
  return d;
}

std::string JsonArray::string(std::size_t i) const {
  const auto& v = (*value_)[i];
  if (!v.is_string())
    throw InputError(source_ + ": " + path_ + "/" + std::to_string(i) + ": expected a string, got " +
                     json_type_name(v));
  return v.get<std::string>();
}

}  // namespace magnav
