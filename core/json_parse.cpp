#include "core/json_parse.hpp"

#include "core/error.hpp"
#include "core/file_bytes.hpp"

namespace magnav {

namespace {

// Line and column (1-based) of a byte offset.
std::pair<std::size_t, std::size_t> line_col(std::string_view text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

}  // namespace

nlohmann::json parse_json_text(std::string_view text, const std::string& source_name) {
  try {
    return nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's byte is 1-based and points just past the offending character.
    std::size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    auto [line, col] = line_col(text, byte);
    std::string what = e.what();
    auto colon = what.find(": ", what.find("parse error"));
    std::string detail = colon == std::string::npos ? what : what.substr(colon + 2);
    throw InputError(source_name + ":" + std::to_string(line) + ":" + std::to_string(col) +
                     ": invalid JSON: " + detail);
  } catch (const nlohmann::json::exception& e) {
    // Number overflow (1e999) and the like carry no position.
    std::string what = e.what();
    auto bracket = what.find("] ");
    throw InputError(source_name +
                     ": invalid JSON: " + (bracket == std::string::npos ? what : what.substr(bracket + 2)));
  }
}

nlohmann::json parse_json_file(const std::string& path) { return parse_json_text(read_file_to_string(path), path); }

}  // namespace magnav
