#include "core/declared_field_json.hpp"

#include <cmath>

#include "core/format.hpp"

namespace magnav {

namespace {

// A cell of a Markdown table: a '|' would end it.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string exact_number_text(double v) {
  if (v == std::floor(v) && std::fabs(v) < 1e18) return format("%.0f", v);
  std::string text = nlohmann::json(v).dump();  // the shortest text that reads back as v
  if (text.ends_with(".0")) text.resize(text.size() - 2);
  return text;
}

std::string default_text(const nlohmann::json& value) {
  if (value.is_null()) return "none";
  if (value.is_number_float()) {
    const double v = value.get<double>();
    return std::isfinite(v) ? exact_number_text(v) : "none";
  }
  if (value.is_string()) return value.get<std::string>();
  if (value.is_array()) {
    std::string out = "[";
    for (const nlohmann::json& e : value) out += (out.size() > 1 ? ", " : "") + default_text(e);
    return out + "]";
  }
  return value.dump();
}

std::string fields_markdown(const std::vector<std::vector<std::string>>& rows) {
  std::string out = "| name | unit | range | default | meaning |\n|---|---|---|---|---|\n";
  for (const std::vector<std::string>& r : rows) {
    out += "|";
    for (const std::string& c : r) out += " " + cell(c) + " |";
    out += "\n";
  }
  return out;
}

}  // namespace magnav
