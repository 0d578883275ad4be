// docs/options.md: every declared field's table (analyze's options, the segmenting rule,
// a course's options, a scenario's fields) as Markdown, made from the tables themselves
// (core/declared_field.hpp). `magnav options` prints it; a test holds the file equal.
#pragma once

#include <string>

namespace magnav {

std::string options_reference_markdown();

}  // namespace magnav
