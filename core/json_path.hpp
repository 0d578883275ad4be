// The one way MagNav names a place in a JSON document, for limits files, sweep columns,
// sweep grids and tuning parameters: a dotted path ("overall.rmse_mm", "segments.2.rmse_mm")
// or an RFC 6901 JSON pointer ("/segments/2/rmse_mm"). In a dotted path each part is an
// object key, or an array index where the value there is an array.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace magnav {

// The JSON pointer a path names. Throws nlohmann::json::exception for a malformed pointer.
nlohmann::json::json_pointer json_pointer_of(std::string_view path);

// The value at `path`, or nullptr when the document has none there.
const nlohmann::json* json_at(const nlohmann::json& doc, std::string_view path);

// Sets the value at a dotted path, creating the objects on the way (a patch document).
void set_json_at(nlohmann::json& doc, std::string_view dotted, nlohmann::json value);

}  // namespace magnav
