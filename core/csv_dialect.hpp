// The CSV dialects loggers write, told apart from their first lines: a UTF-8 byte-order
// mark, a header line written as a '#' comment (numpy.savetxt, the TUMFTM racetrack
// files), comment lines, and ',', ';', tab or whitespace between fields (with decimal
// commas beside ';' or tab, as a spreadsheet in a comma-decimal locale writes them). CRLF
// line ends are read as LF by the parser itself.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace magnav {

enum class CsvDelimiter { comma, semicolon, tab, whitespace };

struct CsvLayout {
  std::size_t bom_bytes = 0;  // 3 for a UTF-8 BOM, skipped
  CsvDelimiter delimiter = CsvDelimiter::comma;
  bool decimal_comma = false;      // "1,5" is 1.5 (only beside ';', tab or whitespace)
  std::size_t header_begin = 0;    // the header's line in the text: its first byte,
  std::size_t header_end = 0;      //   one past its last (before any '\n'),
  std::size_t header_line = 0;     //   its 1-based number
  bool header_is_comment = false;  // written "# name,name": the '#' is not part of it
  std::size_t body_begin = 0;      // the first byte after the header's line
  bool plain() const { return delimiter == CsvDelimiter::comma && !decimal_comma; }
};

// The layout of `text`, from its first lines. Throws InputError naming `source` for a file
// with no header line, or whose header is a comment that does not name the first row's fields.
CsvLayout sniff_csv_layout(std::string_view text, const std::string& source);

// `text` as plain comma-separated CSV, line for line (line numbers are kept; a column
// number in a message counts the rewritten line's bytes), its header's '#' taken off.
std::string to_plain_csv(std::string_view text, const CsvLayout& layout);

// The header's text: its line, without the '#' of a comment header.
std::string_view csv_header_text(std::string_view text, const CsvLayout& layout);

// "semicolon", "tab", ...: for messages.
std::string_view csv_delimiter_name(CsvDelimiter d);

}  // namespace magnav
