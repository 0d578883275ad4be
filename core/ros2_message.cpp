#include "core/ros2_message.hpp"

#include <bit>
#include <charconv>
#include <cstring>
#include <stdexcept>

#include "core/text_lines.hpp"

namespace magnav::ros2 {

namespace {

// The bytes of a primitive; 0: not a number (a string, or a message).
uint8_t primitive_size(std::string_view t) {
  if (t == "bool" || t == "byte" || t == "char" || t == "int8" || t == "uint8") return 1;
  if (t == "int16" || t == "uint16") return 2;
  if (t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "int64" || t == "uint64" || t == "float64") return 8;
  return 0;
}
CdrNumber number_type(std::string_view t) {
  if (t == "float64") return CdrNumber::f64;
  if (t == "float32") return CdrNumber::f32;
  if (t == "int64") return CdrNumber::i64;
  if (t == "uint64") return CdrNumber::u64;
  if (t == "int32") return CdrNumber::i32;
  if (t == "uint32") return CdrNumber::u32;
  if (t == "int16") return CdrNumber::i16;
  if (t == "uint16") return CdrNumber::u16;
  if (t == "int8") return CdrNumber::i8;
  return CdrNumber::u8;  // bool, byte, char, uint8
}

bool is_text(std::string_view t) {
  return t == "string" || t == "wstring" || t.starts_with("string<=") || t.starts_with("wstring<=");
}

// The time types a schema may use without defining them: ROS 2's builtin_interfaces, and
// ROS 1's `time` (two uint32: secs, nsecs) and `duration` (two int32) under the same names.
const std::map<std::string, std::vector<FieldDef>>& builtin_types(RosVersion ros) {
  static const std::map<std::string, std::vector<FieldDef>> kRos2 = {
      {"builtin_interfaces/Time", {{"int32", "sec"}, {"uint32", "nanosec"}}},
      {"builtin_interfaces/Duration", {{"int32", "sec"}, {"uint32", "nanosec"}}},
  };
  static const std::map<std::string, std::vector<FieldDef>> kRos1 = {
      {"builtin_interfaces/Time", {{"uint32", "sec"}, {"uint32", "nanosec"}}},
      {"builtin_interfaces/Duration", {{"int32", "sec"}, {"int32", "nanosec"}}},
  };
  return ros == RosVersion::ros1 ? kRos1 : kRos2;
}

// A field's type as written in package `package`: a primitive as it is, a message with its
// package ("Pose" in geometry_msgs is geometry_msgs/Pose; "Header" is std_msgs/Header).
std::string resolved_type(std::string_view written, const std::string& package, RosVersion ros) {
  if (primitive_size(written) != 0 || is_text(written)) return std::string(written);
  if (ros == RosVersion::ros1 && written == "time") return "builtin_interfaces/Time";
  if (ros == RosVersion::ros1 && written == "duration") return "builtin_interfaces/Duration";
  if (written.find('/') != std::string_view::npos) return normal_type_name(written);
  if (written == "Header") return "std_msgs/Header";
  return package + "/" + std::string(written);
}

FieldDef field_of_line(std::string_view line, const std::string& package, RosVersion ros) {
  const std::vector<std::string_view> words = text::whitespace_fields(line);
  if (words.size() < 2) throw std::invalid_argument("a field line is `type name`, got \"" + std::string(line) + "\"");
  std::string_view type = words[0];
  FieldDef f;
  f.name = std::string(words[1]);
  if (const std::size_t open = type.find('['); open != std::string_view::npos) {
    if (!type.ends_with(']')) throw std::invalid_argument("an array type without its ']': " + std::string(type));
    std::string_view inside = type.substr(open + 1, type.size() - open - 2);
    type = type.substr(0, open);
    if (inside.empty()) {
      f.array = FieldDef::Array::sequence;
    } else {
      const bool bounded = inside.starts_with("<=");
      if (bounded) inside.remove_prefix(2);
      uint32_t n = 0;
      const auto [end, ec] = std::from_chars(inside.data(), inside.data() + inside.size(), n);
      if (ec != std::errc() || end != inside.data() + inside.size()) {
        throw std::invalid_argument("an array bound that is no count: " + std::string(type));
      }
      f.length = n;
      f.array = bounded ? FieldDef::Array::bounded : FieldDef::Array::fixed;
    }
  }
  f.type = resolved_type(type, package, ros);
  return f;
}

std::string package_of(const std::string& type) { return type.substr(0, type.find('/')); }

}  // namespace

std::string normal_type_name(std::string_view name) {
  std::string n(name);
  if (const std::size_t at = n.find("/msg/"); at != std::string::npos) n.erase(at, 4);
  return n;
}

MessageDefs parse_ros2msg(std::string_view root_type, std::string_view text, RosVersion ros) {
  MessageDefs defs;
  defs.root = normal_type_name(root_type);
  std::string current = defs.root;
  defs.types[current];
  text::LineScanner lines(text);
  while (const auto l = lines.next()) {
    std::string_view line = l->text;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    line = text::trim(line);
    if (line.empty()) continue;
    if (line.find_first_not_of('=') == std::string_view::npos) continue;  // a section's separator
    if (line.starts_with("MSG:")) {
      current = normal_type_name(text::trim(line.substr(4)));
      if (current.find('/') == std::string::npos) throw std::invalid_argument("a section of no package: " + current);
      defs.types[current];
      continue;
    }
    // A constant ("uint8 MOVE=1", "uint8 MOVE = 1") is no field of the message; a default
    // ("float64 w 1") is a field.
    const std::vector<std::string_view> words = text::whitespace_fields(line);
    if (words.size() >= 2 &&
        (words[1].find('=') != std::string_view::npos || (words.size() > 2 && words[2].starts_with('=')))) {
      continue;
    }
    defs.types[current].push_back(field_of_line(line, package_of(current), ros));
  }
  // Every message type a field names is defined (or a built-in time type).
  for (const auto& [type, fields] : defs.types) {
    for (const FieldDef& f : fields) {
      if (primitive_size(f.type) != 0 || is_text(f.type) || defs.types.contains(f.type)) continue;
      if (!builtin_types(ros).contains(f.type)) {
        throw std::invalid_argument(type + "." + f.name + ": the schema does not define " + f.type);
      }
    }
  }
  for (const auto& [type, fields] : builtin_types(ros)) defs.types.emplace(type, fields);
  return defs;
}

std::string type_at(const MessageDefs& defs, std::string_view path) {
  std::string type = defs.root;
  while (!path.empty()) {
    const std::size_t dot = path.find('.');
    const std::string_view name = path.substr(0, dot);
    const auto it = defs.types.find(type);
    if (it == defs.types.end()) return "";
    const FieldDef* found = nullptr;
    for (const FieldDef& f : it->second) {
      if (f.name == name) found = &f;
    }
    if (!found || found->array != FieldDef::Array::none) return "";
    type = found->type;
    path = dot == std::string_view::npos ? std::string_view() : path.substr(dot + 1);
  }
  return type;
}

CdrFields::Node CdrFields::compile(const MessageDefs& defs, const FieldDef& field, const std::string& path,
                                   const std::vector<std::string>& paths, std::vector<bool>& found, int depth) {
  if (depth > 32) throw std::invalid_argument("the type nests deeper than 32 (a type that holds itself?)");
  Node element;
  if (const uint8_t size = primitive_size(field.type)) {
    element.kind = Node::Kind::number;
    element.number = number_type(field.type);
    element.size = size;
    if (field.array == FieldDef::Array::none) {
      for (std::size_t i = 0; i < paths.size(); ++i) {
        if (paths[i] == path) {
          element.slot = static_cast<int>(i);
          found[i] = true;
        }
      }
    }
  } else if (is_text(field.type)) {
    element.kind = Node::Kind::text;
    element.size = field.type.starts_with('w') ? 4 : 1;
  } else {
    element.kind = Node::Kind::message;
    const auto it = defs.types.find(field.type);
    if (it == defs.types.end()) throw std::invalid_argument("no definition of " + field.type);
    const bool inside_array = field.array != FieldDef::Array::none;
    for (const FieldDef& f : it->second) {
      // A wanted path never passes through an array: give the element's fields no names.
      element.children.push_back(
          compile(defs, f, inside_array ? std::string("\n") : (path.empty() ? f.name : path + "." + f.name), paths,
                  found, depth + 1));
    }
  }
  if (field.array == FieldDef::Array::none) return element;
  Node array;
  array.kind = field.array == FieldDef::Array::fixed ? Node::Kind::fixed_array : Node::Kind::sequence;
  array.count = field.length;
  array.children.push_back(std::move(element));
  return array;
}

CdrFields::CdrFields(const MessageDefs& defs, const std::vector<std::string>& paths, RosVersion ros) : ros_(ros) {
  std::vector<bool> found(paths.size(), false);
  root_ = compile(defs, FieldDef{defs.root, ""}, "", paths, found, 0);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if (!found[i]) throw std::invalid_argument(defs.root + " has no number field " + paths[i]);
  }
  wanted_ = paths.size();
}

namespace {

struct Cursor {
  const uint8_t* data;
  std::size_t size, at;  // `at` counts from the start of the payload (after CDR's 4-byte header)
  bool swap;
  bool packed;  // ROS 1: no padding before a number
  bool align(std::size_t n) {
    if (packed) return true;
    const std::size_t pad = (n - at % n) % n;
    if (pad > size - at) return false;
    at += pad;
    return true;
  }
  bool take(std::size_t n) {
    if (n > size - at) return false;
    at += n;
    return true;
  }
  bool u32(uint32_t& v) {
    if (!align(4) || size - at < 4) return false;
    uint8_t b[4];
    for (int i = 0; i < 4; ++i) b[i] = data[at + (swap ? 3 - i : i)];
    std::memcpy(&v, b, 4);
    at += 4;
    return true;
  }
};

// A number of the message's byte order (`swap`: not this machine's).
template <class T>
double number_at(const uint8_t* p, bool swap) {
  uint8_t b[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = p[swap ? sizeof(T) - 1 - i : i];
  T v;
  std::memcpy(&v, b, sizeof(T));
  return static_cast<double>(v);
}

double value_of(CdrNumber n, const uint8_t* p, bool swap) {
  switch (n) {
    case CdrNumber::f64:
      return number_at<double>(p, swap);
    case CdrNumber::f32:
      return number_at<float>(p, swap);
    case CdrNumber::i64:
      return number_at<int64_t>(p, swap);
    case CdrNumber::u64:
      return number_at<uint64_t>(p, swap);
    case CdrNumber::i32:
      return number_at<int32_t>(p, swap);
    case CdrNumber::u32:
      return number_at<uint32_t>(p, swap);
    case CdrNumber::i16:
      return number_at<int16_t>(p, swap);
    case CdrNumber::u16:
      return number_at<uint16_t>(p, swap);
    case CdrNumber::i8:
      return number_at<int8_t>(p, swap);
    case CdrNumber::u8:
      return number_at<uint8_t>(p, swap);
  }
  return 0.0;
}

}  // namespace

bool CdrFields::decode(std::span<const uint8_t> message, double* out) const {
  constexpr bool little = std::endian::native == std::endian::little;
  Cursor c{message.data(), message.size(), 0, !little, true};  // ROS 1: little-endian, packed
  if (ros_ == RosVersion::ros2) {
    // The encapsulation: 0x00 0x00 big-endian CDR, 0x00 0x01 little-endian.
    if (message.size() < 4 || message[0] != 0 || message[1] > 1) return false;
    c = {message.data() + 4, message.size() - 4, 0, (message[1] == 1) != little, false};
  }
  std::size_t remaining = wanted_;
  const auto walk = [&](const Node& n, const auto& self) -> bool {
    switch (n.kind) {
      case Node::Kind::number:
        if (!c.align(n.size) || c.size - c.at < n.size) return false;
        if (n.slot >= 0) out[n.slot] = value_of(n.number, c.data + c.at, c.swap), --remaining;
        c.at += n.size;
        return true;
      case Node::Kind::text: {
        uint32_t length = 0;
        return c.u32(length) && c.take(static_cast<std::size_t>(length) * n.size);
      }
      case Node::Kind::message:
        for (const Node& child : n.children) {
          if (!self(child, self)) return false;
          if (remaining == 0) return true;  // every wanted field read: the rest is not walked
        }
        return true;
      case Node::Kind::fixed_array:
      case Node::Kind::sequence: {
        uint32_t count = n.count;
        if (n.kind == Node::Kind::sequence && !c.u32(count)) return false;
        const Node& e = n.children.front();
        if (e.kind == Node::Kind::number) {  // a run of numbers: aligned once, skipped whole
          if (count == 0) return true;
          return c.align(e.size) && c.take(static_cast<std::size_t>(count) * e.size);
        }
        for (uint32_t i = 0; i < count; ++i) {
          if (!self(e, self)) return false;
        }
        return true;
      }
    }
    return false;
  };
  return walk(root_, walk);
}

}  // namespace magnav::ros2
