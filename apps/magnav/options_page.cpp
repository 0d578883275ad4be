#include "apps/magnav/options_page.hpp"

#include <vector>

#include "analysis/analyze.hpp"
#include "core/declared_field_json.hpp"
#include "core/format.hpp"
#include "core/segment_rule.hpp"
#include "core/track_points.hpp"
#include "firmware/params.hpp"
#include "firmware/params_json.hpp"
#include "sim/scenario_fields.hpp"

namespace magnav::cli {

namespace {

// A float parameter as the table declares it: the fewest digits that read back as the same
// float, so that its rounding (0.3f is 0.30000001) is nobody's default.
double float_digits(double v) {
  for (int digits = 1; digits < 9; ++digits) {
    const double d = std::stod(format("%.*g", digits, v));
    if (static_cast<float>(d) == static_cast<float>(v)) return d;
  }
  return v;
}
std::string float_text(double v) { return exact_number_text(float_digits(v)); }

// "hall|ir" -> "hall, ir".
std::string choice_names(const char* choices) {
  std::string out;
  for (const char* c = choices; *c != '\0'; ++c) out += *c == '|' ? std::string(", ") : std::string(1, *c);
  return out;
}

std::string firmware_params_markdown() {
  const fw::FirmwareParams defaults{};
  const nlohmann::json values = fw::firmware_params_to_json(defaults);
  std::size_t n = 0;
  const fw::ParamSpec* table = fw::param_table(&n);
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < n; ++i) {
    const fw::ParamSpec& p = table[i];
    const nlohmann::json& v = values[p.path]["value"];
    nlohmann::json shown = v;
    if (v.is_array()) {
      for (nlohmann::json& e : shown) e = float_digits(e.get<double>());
    } else if (v.is_number_float()) {
      shown = float_digits(v.get<double>());
    }
    const std::string value = default_text(shown);
    const std::string range =
        p.type == fw::ParamType::choice ? choice_names(p.choices) : float_text(p.min) + " to " + float_text(p.max);
    rows.push_back({"`" + std::string(p.path) + "`", p.unit, range, value, ""});
  }
  return fields_markdown(rows);
}

}  // namespace

std::string options_page_markdown() {
  std::string md =
      "<!-- Made by `magnav options > docs/options.md` from the declared tables; "
      "`Cli.OptionsPrintsTheDeclaredTablesAndEachIsAnOption` fails when it differs. -->\n"
      "# Options and fields\n\n"
      "Every setting below is declared once, in a table of its name, unit, range and meaning,\n"
      "its default being its struct's own (`core/declared_field.hpp`). The same table reads\n"
      "it from a file or from Python and makes the command line's option, so the three cannot\n"
      "disagree. On the command line an option is `--` and its name with `-` for `_`\n"
      "(`--lost-threshold-mm`); in Python it is the keyword of its name (`lost_threshold_mm=`).\n"
      "A range \"a to b\" includes both ends; \"none\" as a default means unset (no time window,\n"
      "the course's own width).\n\n"
      "## `magnav analyze` and `magnav.analyze`\n\n"
      "Besides `--channel` (`true`, `estimated`, `auto`), `--rename NEW=OLD` and `--route`, which\n"
      "[cli.md](cli.md) describes:\n\n";
  md += declared_fields_markdown(analysis_option_fields(), FieldSpelling::file);
  md +=
      "\n## Segmenting a track from its curvature\n\n"
      "For a track that declares no regions (`magnav track info`, `magnav analyze`,\n"
      "`magnav.Track.load`); [analysis.md](analysis.md) says what each region kind is.\n\n";
  md += declared_fields_markdown(segment_rule_fields(), FieldSpelling::file);
  md +=
      "\n## What a course does not say itself\n\n"
      "For a track given as a CSV of points, or a JSON track whose line is to be read wider:\n\n";
  md += declared_fields_markdown(course_option_fields(), FieldSpelling::file);
  md +=
      "\n## A scenario's fields\n\n"
      "By their dotted path in a scenario file (`robot.` also in a robot file, without the\n"
      "prefix), in `simulate --set PATH=VALUE` and in a sweep's grid; the defaults are the\n"
      "paper's robot; [formats.md](formats.md) says what the groups are.\n\n";
  md += declared_fields_markdown(sim::scenario_fields(), FieldSpelling::file);
  md +=
      "\n## The firmware's parameters\n\n"
      "Under `robot.firmware.` (in a robot file, `firmware.`): the controller's own table\n"
      "(`firmware/params.cpp`), kept apart because the firmware allocates nothing; a choice's\n"
      "names are its range.\n\n";
  md += firmware_params_markdown();
  return md;
}

}  // namespace magnav::cli
