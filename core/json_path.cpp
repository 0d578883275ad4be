#include "core/json_path.hpp"

namespace magnav {

namespace {

// RFC 6901 escapes, so that keys holding '/' or '~' still resolve.
std::string escape_pointer_part(std::string_view part) {
  std::string out;
  for (char c : part) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

template <class Fn>
void for_each_dotted_part(std::string_view dotted, Fn&& fn) {
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    const bool last = dot == std::string_view::npos;
    fn(dotted.substr(start, last ? std::string_view::npos : dot - start), last);
    if (last) return;
    start = dot + 1;
  }
}

}  // namespace

nlohmann::json::json_pointer json_pointer_of(std::string_view path) {
  if (!path.empty() && path.front() == '/') return nlohmann::json::json_pointer(std::string(path));
  std::string p;
  for_each_dotted_part(path, [&](std::string_view part, bool) { p += "/" + escape_pointer_part(part); });
  return nlohmann::json::json_pointer(p);
}

const nlohmann::json* json_at(const nlohmann::json& doc, std::string_view path) {
  nlohmann::json::json_pointer ptr;
  try {
    ptr = json_pointer_of(path);
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
  if (!doc.contains(ptr)) return nullptr;
  return &doc.at(ptr);
}

void set_json_at(nlohmann::json& doc, std::string_view dotted, nlohmann::json value) {
  nlohmann::json* cur = &doc;
  for_each_dotted_part(dotted, [&](std::string_view key, bool last) {
    if (!cur->is_object()) *cur = nlohmann::json::object();
    cur = &(*cur)[std::string(key)];
    if (last) *cur = std::move(value);
  });
}

}  // namespace magnav
