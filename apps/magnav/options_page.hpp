// docs/options.md: every declared field's table (analyze's options, the segmenting rule,
// a course's options, a scenario's fields) as Markdown, made from the tables themselves
// (core/declared_field.hpp). The command line's page, so it spells the options as flags;
// `magnav options` prints it and Cli.OptionsPrintsTheDeclaredTablesAndEachIsAnOption holds
// the file equal.
#pragma once

#include <string>

namespace magnav::cli {

std::string options_page_markdown();

}  // namespace magnav::cli
