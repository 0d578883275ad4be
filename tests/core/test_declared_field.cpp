// The declared-field mechanism (core/declared_field.hpp) on a struct of its own, one field
// of every kind, and the real tables of core (the segmenting rule, a course's options):
// what is read is what is written back, and a wrong value is refused and changes nothing.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "core/declared_field_json.hpp"
#include "core/segment_rule.hpp"
#include "core/track_points.hpp"

namespace magnav {
namespace {

struct Inner {
  double gain_per_mm = 2.5;
};
struct Settings {
  Inner inner;
  std::optional<double> width_mm;
  int count = 3;
  uint64_t seed = 7;
  bool on = true;
  std::string label = "x";
  double points_mm[4] = {1, 2, 3, 4};
  double window_s = std::numeric_limits<double>::infinity();
};

std::span<const DeclaredField<Settings>> settings_fields() {
  using S = Settings;
  static const DeclaredField<S> kFields[] = {
      {"inner.gain_per_mm", "1/mm", Bounds::positive(), "a gain | with a bar",
       field_of<S>(MAGNAV_MEMBER(inner.gain_per_mm))},
      {"width_mm", "mm", Bounds::closed(1, 10), "", field_of<S>(MAGNAV_MEMBER(width_mm))},
      {"count", "", Bounds::closed(2, 4), "", field_of<S>(MAGNAV_MEMBER(count))},
      {"seed", "", Bounds::closed(0, 1e15), "", field_of<S>(MAGNAV_MEMBER(seed))},
      {"on", "", {}, "", field_of<S>(MAGNAV_MEMBER(on))},
      {"label", "", {}, "", field_of<S>(MAGNAV_MEMBER(label))},
      // As many points as `count` says.
      {"points_mm", "mm", Bounds::closed(-5, 5), "",
       array_of<S>([](auto& s) { return std::span(s.points_mm).first(static_cast<std::size_t>(s.count)); })},
      {"window_s", "s", {}, "", field_of<S>(MAGNAV_MEMBER(window_s))},
  };
  return kFields;
}

const DeclaredField<Settings>& field(const char* name) {
  const DeclaredField<Settings>* f = find_declared_field(settings_fields(), name);
  EXPECT_NE(f, nullptr) << name;
  return *f;
}

TEST(DeclaredFields, EachKindReadsBackWhatWasSetAndReachesItsMember) {
  Settings s;
  const nlohmann::json values = nlohmann::json::parse(
      R"({"inner.gain_per_mm": 0.125, "width_mm": 4.5, "count": 2, "seed": 123456789012, "on": false,
          "label": "y", "points_mm": [-5, 5], "window_s": 3.5})");
  for (const auto& [name, v] : values.items()) {
    EXPECT_FALSE(set_field_json(s, field(name.c_str()), v).has_value()) << name;
    EXPECT_EQ(field_json(s, field(name.c_str())), v) << name;
  }
  EXPECT_EQ(s.inner.gain_per_mm, 0.125);
  EXPECT_EQ(s.width_mm, 4.5);
  EXPECT_EQ(s.count, 2);
  EXPECT_EQ(s.seed, 123456789012u);
  EXPECT_FALSE(s.on);
  EXPECT_EQ(s.label, "y");
  EXPECT_EQ(s.points_mm[0], -5);
  EXPECT_EQ(s.points_mm[1], 5);
  EXPECT_EQ(s.points_mm[2], 3) << "past the count, untouched";
  EXPECT_EQ(s.window_s, 3.5);
  EXPECT_FALSE(set_field_json(s, field("width_mm"), nullptr).has_value());
  EXPECT_FALSE(s.width_mm.has_value()) << "null unsets an optional, as field_json writes it";
  EXPECT_TRUE(field_json(s, field("width_mm")).is_null());
}

TEST(DeclaredFields, AWrongValueIsRefusedWithWhyAndChangesNothing) {
  struct Case {
    const char* name;
    const char* json;
    const char* at;
    const char* why;
  };
  const Case cases[] = {
      {"inner.gain_per_mm", "0", "", "must be > 0 (got 0)"},
      {"inner.gain_per_mm", "\"1\"", "", "expected a number, got a string"},
      {"width_mm", "11", "", "must be <= 10 (got 11)"},
      {"width_mm", "\"wide\"", "", "expected a number, got a string"},
      {"count", "2.5", "", "expected an integer, got a number"},
      {"count", "5", "", "must be in [2, 4] (got 5)"},
      {"seed", "-1", "", "must be in [0, 1000000000000000] (got -1)"},
      {"on", "1", "", "expected a boolean, got a number"},
      {"label", "3", "", "expected a string, got a number"},
      {"points_mm", "[1, 2]", "", "expected 3 values (mm)"},
      {"points_mm", "[1, 2, 9]", "/2", "must be <= 5 (got 9)"},
      {"points_mm", "3", "", "expected an array, got a number"},
  };
  for (const Case& c : cases) {
    Settings s;
    const nlohmann::json before = field_json(s, field(c.name));
    const std::optional<FieldError> e = set_field_json(s, field(c.name), nlohmann::json::parse(c.json));
    ASSERT_TRUE(e.has_value()) << c.name << " = " << c.json;
    EXPECT_EQ(e->at, c.at) << c.name;
    EXPECT_EQ(e->why, c.why) << c.name;
    EXPECT_EQ(field_json(s, field(c.name)), before) << c.name << ": a refused value must leave the field as it was";
  }
}

// Any value inside a real table's bounds is taken and written back as given; one just
// outside is refused.
template <class Root>
void expect_round_trips(std::span<const DeclaredField<Root>> table, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const DeclaredField<Root>& f : table) {
    if (field_kind(f) == FieldKind::boolean) {
      for (bool b : {true, false}) {
        Root r;
        EXPECT_FALSE(set_field_json(r, f, b).has_value());
        EXPECT_EQ(field_json(r, f), b);
      }
      continue;
    }
    const double lo = f.bounds.ge ? *f.bounds.ge : f.bounds.gt ? *f.bounds.gt : -1e3;
    const double hi = f.bounds.le ? *f.bounds.le : lo + 1e4;
    for (int i = 0; i < 20; ++i) {
      double v = lo + unit(rng) * (hi - lo);
      if (f.bounds.gt && v <= *f.bounds.gt) v = *f.bounds.gt + 1e-9;
      Root r;
      EXPECT_FALSE(set_field_json(r, f, v).has_value()) << f.name << " = " << v;
      EXPECT_EQ(field_json(r, f).template get<double>(), v) << f.name;
    }
    if (f.bounds.ge || f.bounds.gt) {
      Root r;
      const nlohmann::json before = field_json(r, f);
      EXPECT_TRUE(set_field_json(r, f, lo - 1.0).has_value()) << f.name;
      EXPECT_EQ(field_json(r, f), before) << f.name;
    }
  }
}

TEST(DeclaredFields, CoreTablesTakeAnyValueInTheirBoundsAndRefuseOneOutside) {
  std::mt19937 rng(46);
  expect_round_trips(segment_rule_fields(), rng);
  expect_round_trips(course_option_fields(), rng);
}

TEST(DeclaredFields, TheMarkdownTableShowsDefaultsFromTheStructAndEscapesBars) {
  const std::string md = declared_fields_markdown(settings_fields(), FieldSpelling::file);
  EXPECT_NE(md.find("| `inner.gain_per_mm` | 1/mm | > 0 | 2.5 | a gain \\| with a bar |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `width_mm` | mm | 1 to 10 | none |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `points_mm` | mm | -5 to 5 | [1, 2, 3] |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `window_s` | s |  | none |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `seed` |  | 0 to 1000000000000000 | 7 |"), std::string::npos) << md;
  const std::string cli = declared_fields_markdown(settings_fields(), FieldSpelling::cli);
  EXPECT_NE(cli.find("| `--inner.gain-per-mm` |"), std::string::npos) << cli;
}

}  // namespace
}  // namespace magnav
