// printf into a std::string, for labels and messages (the compiler checks the format).
#pragma once

#include <string>
#include <string_view>

namespace magnav {

[[gnu::format(printf, 1, 2)]] std::string format(const char* fmt, ...);

// A number as a stream prints it (six significant digits, no trailing zeros: "0.1",
// "9.79997", "1e+06"), for messages that quote a value.
std::string number_text(double v);

// "1 seed", "3 seeds": a count and its noun, singular for one (the noun's plural adds "s").
std::string counted(long long n, const std::string& noun);

// Text made safe inside XML, SVG or HTML, as content or a double-quoted attribute value:
// & < > " as entities (an apostrophe needs none there).
std::string markup_escape(const std::string& s);

// Bytes as base64 (RFC 4648, padded), for data: URIs (an SVG's image, a page's video).
std::string base64_encode(std::string_view bytes);

// "IR Optical (Control)" -> "ir-optical-control": a folder or anchor name for a run
// ("run" for a name with no letter or digit).
std::string name_slug(const std::string& name);

}  // namespace magnav
