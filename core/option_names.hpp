// Options named in a library's messages by their declared names (t_start, route_end_tag,
// figures), each front end spelling them as its users pass them: the command line as its
// flag, Python as its keyword. A library writes the name between backquotes (option_ref);
// the CLI's and Python's error and progress printers spell every such name.
#pragma once

#include <string>
#include <string_view>

namespace magnav {

// "`t_start`": an option by its declared name, to be spelled by the front end.
std::string option_ref(std::string_view declared);

enum class OptionSpelling { cli, python };
// Every `name` of a message (a lower-case declared name between backquotes) as the front
// end spells it: on the command line its flag (two dashes, '-' for '_'), in Python its
// keyword (t_start=).
std::string spell_options(std::string_view message, OptionSpelling spelling);

}  // namespace magnav
