// JSON text to a document, with a syntax error reported where it is in the file.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace magnav {

// Parses a JSON document; syntax errors are reported as "FILE:LINE:COL: invalid JSON: ..."
// (InputError).
nlohmann::json parse_json_file(const std::string& path);
nlohmann::json parse_json_text(std::string_view text, const std::string& source_name);

}  // namespace magnav
