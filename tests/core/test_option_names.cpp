#include <gtest/gtest.h>

#include "core/option_names.hpp"

namespace magnav {
namespace {

// A library names an option by its declared name; each front end spells it as its users
// pass it, and leaves every other backquoted text (a command, a dotted field) as it is.
TEST(OptionNames, EachFrontEndSpellsTheDeclaredNamesItsOwnWay) {
  const std::string m = "log.csv: " + option_ref("t_start") + "/" + option_ref("t_end") + " need a clock; " +
                        option_ref("route_end_tag") +
                        " 3; see `magnav sweep` and `robot.firmware.steering.kp`, `Column`, ``, and a stray `";
  EXPECT_EQ(spell_options(m, OptionSpelling::cli),
            "log.csv: --t-start/--t-end need a clock; --route-end-tag 3; see `magnav sweep` and "
            "`robot.firmware.steering.kp`, `Column`, ``, "
            "and a stray `");
  EXPECT_EQ(spell_options(m, OptionSpelling::python),
            "log.csv: t_start=/t_end= need a clock; route_end_tag= 3; see `magnav sweep` and "
            "`robot.firmware.steering.kp`, `Column`, ``, "
            "and a stray `");
  EXPECT_EQ(spell_options("no option here", OptionSpelling::cli), "no option here");
  EXPECT_EQ(spell_options(option_ref("figure2"), OptionSpelling::cli), "--figure2");
}

}  // namespace
}  // namespace magnav
