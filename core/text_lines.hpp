// Lines and fields of a text log, for the readers that tell a format from its first lines
// and read the formats that are not comma CSV (csv_dialect, log_read): a line scanner that
// numbers lines and drops a CR before the LF, trimming, and whitespace-separated fields.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

namespace magnav::text {

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// A line that holds nothing, or a '#' comment.
inline bool is_blank_or_comment(std::string_view line) {
  const std::string_view t = trim(line);
  return t.empty() || t.front() == '#';
}

inline std::vector<std::string_view> whitespace_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  for (std::size_t i = 0; i < line.size();) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i == line.size()) break;
    const std::size_t from = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    fields.push_back(line.substr(from, i - from));
  }
  return fields;
}

struct Line {
  std::size_t begin = 0, end = 0, number = 0;  // byte offsets in the text (end: before any CR LF), 1-based
  std::string_view text;
};

// The text's lines in order, from byte `from` on.
class LineScanner {
 public:
  explicit LineScanner(std::string_view text, std::size_t from = 0) : text_(text), pos_(from) {}
  std::optional<Line> next() {
    if (pos_ >= text_.size()) return std::nullopt;
    Line l;
    l.begin = pos_;
    const std::size_t nl = text_.find('\n', pos_);
    l.end = nl == std::string_view::npos ? text_.size() : nl;
    pos_ = nl == std::string_view::npos ? text_.size() : nl + 1;
    if (l.end > l.begin && text_[l.end - 1] == '\r') --l.end;
    l.text = text_.substr(l.begin, l.end - l.begin);
    l.number = ++number_;
    return l;
  }
  std::size_t position() const { return pos_; }  // the next line's first byte

 private:
  std::string_view text_;
  std::size_t pos_;
  std::size_t number_ = 0;
};

}  // namespace magnav::text
