// The validation's pieces: the designs (Latin hypercube strata, Morris steps and indices on
// functions whose effects are known), the spec's checks, and a small run end to end.
#include <cmath>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/stats.hpp"
#include "experiments/sampling.hpp"
#include "experiments/validation.hpp"
#include "experiments/validation_report.hpp"
#include "experiments/validation_spec.hpp"
#include "tests/support/test_support.hpp"

namespace magnav::experiments {
namespace {

TEST(Sampling, LatinHypercubePutsOnePointInEveryStratumOfEveryFactor) {
  const std::size_t n = 37, k = 5;
  const auto x = latin_hypercube(n, k, sim::Rng(3));
  ASSERT_EQ(x.size(), n);
  for (std::size_t f = 0; f < k; ++f) {
    std::set<std::size_t> strata;
    for (const auto& p : x) {
      ASSERT_GE(p[f], 0.0);
      ASSERT_LT(p[f], 1.0);
      strata.insert(static_cast<std::size_t>(p[f] * n));
    }
    EXPECT_EQ(strata.size(), n) << "factor " << f;
  }
  EXPECT_EQ(latin_hypercube(n, k, sim::Rng(3)), x) << "deterministic";
  EXPECT_NE(latin_hypercube(n, k, sim::Rng(4)), x);
}

TEST(Sampling, MorrisTrajectoriesMoveEachFactorOnceByDelta) {
  const std::size_t k = 6;
  const int levels = 4;
  const double delta = levels / (2.0 * (levels - 1));
  for (const MorrisTrajectory& t : morris_trajectories(20, k, levels, sim::Rng(5))) {
    ASSERT_EQ(t.points.size(), k + 1);
    std::set<std::size_t> moved(t.factor.begin(), t.factor.end());
    EXPECT_EQ(moved.size(), k);
    for (std::size_t i = 0; i < k; ++i) {
      EXPECT_NEAR(std::fabs(t.step[i]), delta, 1e-12);
      for (std::size_t f = 0; f < k; ++f) {
        const double d = t.points[i + 1][f] - t.points[i][f];
        EXPECT_NEAR(d, f == t.factor[i] ? t.step[i] : 0.0, 1e-12);
        EXPECT_GE(t.points[i + 1][f], -1e-12);
        EXPECT_LE(t.points[i + 1][f], 1.0 + 1e-12);
      }
    }
  }
}

// y = 3 x0 + x2^2: x0's effect is 3 everywhere, x1 has none, x2's varies with where it is.
TEST(Sampling, MorrisIndicesRecoverKnownEffects) {
  const std::size_t k = 3;
  const auto design = morris_trajectories(30, k, 4, sim::Rng(9));
  std::vector<std::vector<std::optional<double>>> y;
  for (const MorrisTrajectory& t : design) {
    y.emplace_back();
    for (const auto& x : t.points) y.back().push_back(3 * x[0] + x[2] * x[2]);
  }
  const auto m = morris_indices(design, y, k);
  EXPECT_NEAR(m[0].mu_star, 3.0, 1e-9);
  EXPECT_NEAR(m[0].sigma, 0.0, 1e-9);
  EXPECT_EQ(m[1].mu_star, 0.0);
  EXPECT_GT(m[2].mu_star, 0.5);
  EXPECT_GT(m[2].sigma, 0.1) << "a nonlinear effect spreads";
  EXPECT_EQ(m[0].effects, 30u);
  // A missing output drops the steps on either side of it, not the whole trajectory.
  y[0][0] = std::nullopt;
  EXPECT_EQ(morris_indices(design, y, k)[design[0].factor[0]].effects, 29u);
}

TEST(Stats, QuantileInterpolatesBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(quantile_of({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile_of({4, 1, 3, 2}, 0.05), 1.15);
  EXPECT_DOUBLE_EQ(quantile_of({4, 1, 3, 2}, 1.0), 4.0);
  EXPECT_TRUE(std::isnan(quantile_of({}, 0.5)));
}

std::vector<ValidationColumn> paper_columns() {
  return {{"ir", "IR", test::source_path("scenarios/paper-ir.json"), Channel::truth},
          {"magnetic", "magnetic", test::source_path("scenarios/paper-magnetic.json"), Channel::estimated}};
}

// A spec of three parameters and four cells, small enough to run in a test.
std::string small_spec(const std::string& cells_extra = "", const std::string& params_extra = "",
                       const std::string& hypotheses = "[]") {
  return R"({"samples": 6, "morris": {"trajectories": 2, "levels": 4}, "seed": 1,
    "cells": [
      {"name": "IR turn", "column": "ir", "table_row": "t", "error_metric": "by_kind.turn90.max_abs_mm", "paper": 17},
      {"name": "mag turn", "column": "magnetic", "table_row": "t", "error_metric": "by_kind.turn90.max_abs_mm", "paper": 9},
      {"name": "mag rmse", "column": "magnetic", "table_row": "r", "error_metric": "overall.rmse_mm", "paper": 2.5,
       "completed_runs_only": true},
      {"name": "mag completes", "column": "magnetic", "table_row": "c", "run_metric": "status", "paper_status": "completed",
       "role": "input", "why": "structural"})" +
         cells_extra + R"(],
    "landmarks": [{"name": "mag turn peak at", "column": "magnetic", "table_row": "Fig.", "error_metric": "by_kind.turn90.peak_at_mm",
                   "paper": 400, "unit": "mm", "why": "where the corner error peaks"}],
    "provenance": "p.json",
    "default_rule": "most predicted cells inside",
    "hypotheses": )" +
         hypotheses + R"(,
    "parameters": [
      {"path": "robot.plant.com_height_m", "uniform": [0.04, 0.05], "source": "estimate"},
      {"path": "robot.ir.threshold_v", "uniform": [1.85, 2.05], "source": "estimate"},
      {"path": "robot.hall.noise_v_rms", "uniform": [0.003, 0.004], "source": "a note"})" +
         params_extra + R"(],
    "alternatives": {"seeds": 2, "windows": [{"name": "wide", "turn_before_mm": 50, "turn_after_mm": 250}]}})";
}

// The provenance the small spec names: its three sampled parameters and its fitted knob.
std::string small_provenance(const std::string& extra = "") {
  return R"({"parameters": [
    {"path": "robot.plant.com_height_m", "kind": "estimate", "source": "the layout"},
    {"path": "robot.ir.threshold_v", "kind": "estimate", "source": "set by hand"},
    {"path": "robot.hall.noise_v_rms", "kind": "estimate", "source": "a note", "history": "once fitted"},
    {"path": "robot.firmware.ir.lost_states", "kind": "fitted", "fitted_to": ["IR turn"], "commit": "abc", "source": "a grid"})" +
         extra + "]}";
}

std::string load_error(const std::string& text, const std::string& provenance = small_provenance()) {
  test::TempDir dir;
  dir.write("p.json", provenance);
  try {
    load_validation_spec(dir.write("v.json", text), paper_columns());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ValidationSpec, RefusesWhatWouldMakeTheComparisonDishonest) {
  EXPECT_EQ(load_error(small_spec()), "");
  // A role is not declared but read off the record: only "input" is, with its why.
  EXPECT_NE(
      load_error(
          small_spec(
              R"(, {"name": "c", "column": "ir", "table_row": "t", "error_metric": "overall.rmse_mm", "paper": 1, "role": "calibrated", "why": "w"})"))
          .find("/cells/4/role: only \"input\" is declared"),
      std::string::npos);
  EXPECT_NE(
      load_error(
          small_spec(
              R"(, {"name": "c", "column": "ir", "table_row": "t", "error_metric": "overall.rmse_mm", "paper": 1, "why": "w"})"))
          .find("/cells/4/why: only for an input cell"),
      std::string::npos);
  // A sampled parameter with no provenance; a fitted parameter that does not say what it
  // was fitted to, or names no cell.
  const std::string unsourced = R"(, {"path": "robot.plant.body_mass_kg", "uniform": [1.1, 1.4], "source": "x"})";
  EXPECT_NE(load_error(small_spec("", unsourced)).find("robot.plant.body_mass_kg has no entry in"), std::string::npos);
  EXPECT_NE(load_error(
                small_spec(),
                R"({"parameters": [{"path": "robot.ir.threshold_v", "kind": "fitted", "source": "s", "commit": "c"}]})")
                .find("/parameters/0/fitted_to: missing required key"),
            std::string::npos);
  EXPECT_NE(
      load_error(
          small_spec(),
          small_provenance(
              R"(, {"path": "robot.plant.body_mass_kg", "kind": "fitted", "source": "s", "commit": "c", "fitted_to": ["nope"]})"))
          .find("fitted_to: no Table I cell \"nope\""),
      std::string::npos);
  EXPECT_NE(load_error(small_spec(),
                       small_provenance(R"(, {"path": "robot.plant.body_mass_kg", "kind": "guess", "source": "s"})"))
                .find("/kind"),
            std::string::npos);
  // A variant may not re-fit a fitted knob, must say why before it runs, and sets values the
  // scenario accepts.
  EXPECT_NE(
      load_error(
          small_spec("", "", R"([{"name": "h", "rationale": "r", "patch": {"robot.firmware.ir.lost_states": 3}}])"))
          .find("a variant may not re-fit it"),
      std::string::npos);
  EXPECT_NE(
      load_error(
          small_spec("", "", R"([{"name": "h", "rationale": "", "patch": {"robot.firmware.hall.logged": "raw"}}])"))
          .find("/rationale"),
      std::string::npos);
  EXPECT_NE(
      load_error(
          small_spec("", "", R"([{"name": "h", "rationale": "r", "patch": {"robot.firmware.hall.logged": "cooked"}}])"))
          .find("/patch/robot.firmware.hall.logged"),
      std::string::npos);
  EXPECT_EQ(
      load_error(small_spec(
          "", "",
          R"([{"name": "h", "rationale": "r", "columns": ["magnetic"], "patch": {"robot.firmware.hall.logged": "raw"}}])")),
      "");
  // A fitted parameter may be set only to re-derive it by a blind rule, listed as such; a
  // variant's prior replaces a sampled parameter's only.
  EXPECT_EQ(
      load_error(small_spec("", "", R"([{"name": "h", "rationale": "r", "rederived": ["robot.firmware.ir.lost_states"],
                                               "patch": {"robot.firmware.ir.lost_states": 3}, "priors": {"robot.ir.threshold_v": [1.9, 2.0]}}])")),
      "");
  EXPECT_NE(
      load_error(
          small_spec(
              "", "",
              R"([{"name": "h", "rationale": "r", "rederived": ["robot.firmware.ir.lost_states"], "patch": {}}])"))
          .find("the patch does not set it"),
      std::string::npos);
  EXPECT_NE(
      load_error(
          small_spec(
              "", "",
              R"([{"name": "h", "rationale": "r", "rederived": ["robot.ir.threshold_v"], "patch": {"robot.ir.threshold_v": 2}}])"))
          .find("is no fitted parameter"),
      std::string::npos);
  EXPECT_NE(
      load_error(
          small_spec(
              "", "",
              R"([{"name": "h", "rationale": "r", "patch": {}, "priors": {"robot.plant.body_mass_kg": [1, 2]}}])"))
          .find("not a sampled parameter"),
      std::string::npos);
  // An input cell must say why; a prior outside the field's range; a field that does not exist.
  EXPECT_NE(
      load_error(
          small_spec(
              R"(, {"name": "x", "column": "ir", "table_row": "t", "run_metric": "distance_mm", "paper": 800, "role": "input"})"))
          .find("/cells/4/why"),
      std::string::npos);
  EXPECT_NE(
      load_error(
          small_spec("", R"(, {"path": "robot.plant.wheel_radius_mismatch", "uniform": [0, 0.2], "source": "x"})"))
          .find("/parameters/3/uniform"),
      std::string::npos);
  EXPECT_NE(load_error(small_spec("", R"(, {"path": "robot.plant.no_such", "uniform": [0, 1], "source": "x"})"))
                .find("/parameters/3/path"),
            std::string::npos);
  // A metric, divisor or status cell metrics.json has no figure for is refused at its path.
  EXPECT_NE(
      load_error(
          small_spec(
              R"(, {"name": "x", "column": "ir", "table_row": "t", "error_metric": "by_kind.turn90.max_mm", "paper": 1})"))
          .find("/cells/4/error_metric: metrics.json has no figure at \"by_kind.turn90.max_mm\""),
      std::string::npos);
  EXPECT_NE(
      load_error(
          small_spec(
              R"(, {"name": "x", "column": "ir", "table_row": "t", "error_metric": "overall.rmse_mm", "divide_by": "overall.mean", "paper": 1})"))
          .find("/cells/4/divide_by"),
      std::string::npos);
  EXPECT_NE(
      load_error(
          small_spec(
              R"(, {"name": "x", "column": "ir", "table_row": "t", "run_metric": "status_reason", "paper_status": "completed"})"))
          .find("/cells/4/run_metric: a paper_status cell reads the run's status"),
      std::string::npos);
  // A paper value and "the paper gives none" at once.
  EXPECT_NE(
      load_error(
          small_spec(
              R"(, {"name": "x", "column": "ir", "table_row": "t", "run_metric": "pitch.std_deg", "paper": 1, "paper_none": true})"))
          .find("exactly one of paper, paper_below, paper_above, paper_status, paper_none"),
      std::string::npos);
  EXPECT_NE(
      load_error(
          small_spec(
              R"(, {"name": "x", "column": "nope", "table_row": "t", "run_metric": "status", "paper_status": "completed"})"))
          .find("no column \"nope\""),
      std::string::npos);
}

// Each cell's role follows from the provenance: calibrated where a fitted parameter names
// it, or names Table I as a whole (every Table I cell, never a landmark or an input);
// predicted otherwise, its why the fits that make it calibrated.
TEST(ValidationSpec, EachCellsRoleIsWhatTheProvenanceRecords) {
  test::TempDir dir;
  const auto roles_with = [&](const std::string& provenance) {
    dir.write("p.json", provenance);
    const ValidationSpec spec = load_validation_spec(dir.write("v.json", small_spec()), paper_columns());
    std::map<std::string, CellRole> roles;
    for (const ValidationCell& c : spec.cells) roles[c.name] = c.role;
    return std::pair{roles, spec};
  };
  const auto [named, named_spec] = roles_with(small_provenance());
  EXPECT_EQ(named.at("IR turn"), CellRole::calibrated);
  EXPECT_EQ(named.at("mag turn"), CellRole::predicted);
  EXPECT_EQ(named.at("mag rmse"), CellRole::predicted);
  EXPECT_EQ(named.at("mag completes"), CellRole::input);
  EXPECT_EQ(named.at("mag turn peak at"), CellRole::landmark);
  EXPECT_NE(named_spec.cells[0].why.find("robot.firmware.ir.lost_states to this cell"), std::string::npos)
      << named_spec.cells[0].why;
  const auto [whole, whole_spec] = roles_with(small_provenance(
      R"(, {"path": "robot.firmware.steering.kd_mm_s_per_mm_per_s", "kind": "fitted", "knob": "kd", "fitted_to": ["Table I"], "commit": "c", "source": "a grid"})"));
  for (const char* c : {"IR turn", "mag turn", "mag rmse"}) EXPECT_EQ(whole.at(c), CellRole::calibrated) << c;
  EXPECT_EQ(whole.at("mag completes"), CellRole::input);
  EXPECT_EQ(whole.at("mag turn peak at"), CellRole::landmark);
  EXPECT_NE(whole_spec.cells[1].why.find("kd to Table I as a whole"), std::string::npos) << whole_spec.cells[1].why;
}

TEST(Validation, BandsSensitivityAndAlternativesFromASmallRun) {
  test::TempDir dir;
  dir.write("p.json", small_provenance());
  const ValidationSpec spec = load_validation_spec(dir.write("v.json", small_spec()), paper_columns());
  const ValidationResult r = run_validation(spec, paper_columns(), 0, 0, 2, nullptr);
  EXPECT_EQ(r.runs, 2 * (6 + 2 * (3 + 2)));
  ASSERT_EQ(r.cells.size(), 5u) << "four cells and a landmark";
  EXPECT_EQ(r.cells[4].cell.role, CellRole::landmark);
  for (const CellResult& c : r.cells) {
    EXPECT_GT(c.band.runs, 0u) << c.cell.name;
    EXPECT_LE(c.band.p05, c.band.median) << c.cell.name;
    EXPECT_LE(c.band.median, c.band.p95) << c.cell.name;
    EXPECT_EQ(c.sensitivity.size(), 3u);
    EXPECT_EQ(c.windows.size(), 1u);
  }
  EXPECT_EQ(r.cells[0].channel, Channel::truth);
  EXPECT_EQ(r.cells[1].channel, Channel::estimated);
  EXPECT_EQ(r.cells[1].other_channel, Channel::truth);
  EXPECT_TRUE(r.cells[1].other.has_value());
  EXPECT_FALSE(r.cells[3].channel) << "a run-wide cell has no channel";
  ASSERT_TRUE(r.cells[3].band.share.has_value());
  // The IR comparator's threshold cannot move the magnetic robot: its effect there is 0,
  // exactly, while the COM height does move it.
  EXPECT_EQ(r.cells[1].sensitivity[1].mu_star, 0.0);
  EXPECT_GT(r.cells[1].sensitivity[0].mu_star, 0.0);
  // A wider turn window holds at least the declared one's max.
  EXPECT_GE(r.cells[1].windows[0].median, r.cells[1].nominal.median - 1e-12);
  // Same spec, same numbers; and the JSON carries what the issue names.
  const ValidationResult again = run_validation(spec, paper_columns(), 0, 0, 1, nullptr);
  const nlohmann::json j = validation_to_json(spec, r);
  EXPECT_EQ(validation_to_json(spec, again).dump(), j.dump());
  for (const auto& c : j["cells"]) {
    for (const char* key : {"name", "column", "paper", "median", "p05", "p95", "role", "channel"}) {
      EXPECT_TRUE(c.contains(key)) << c["name"] << " " << key;
    }
  }
  ASSERT_EQ(j["parameters"].size(), 4u) << "every provenance entry";
  EXPECT_EQ(j["parameters"][0]["kind"], "estimate");
  EXPECT_EQ(j["parameters"][0]["prior"]["uniform"][1], 0.05);
  EXPECT_EQ(j["parameters"][2]["history"], "once fitted");
  EXPECT_EQ(j["parameters"][3]["kind"], "fitted");
  EXPECT_EQ(j["parameters"][3]["fitted_to"][0], "IR turn");
  EXPECT_EQ(j["parameters"][3]["value"], 2.5);
  EXPECT_EQ(j["calibrated"]["count"], 1u);
  EXPECT_EQ(j["calibrated"]["verdict"], "within the budget");
  EXPECT_EQ(j["sensitivity"]["cells"].size(), 5u);
  EXPECT_NE(validation_to_markdown(spec, r).find("| mag completes | run | input | completed |"), std::string::npos);
}

// A landmark read along windows of its own: each set's corner windows to +520 mm hold more
// samples than the declared +150 mm ones, and at least their largest error, set by set; the
// nominal band is read along the same windows. Only a landmark may have one, and it says why.
TEST(Validation, ALandmarksOwnWindowIsWhereItsValuesAreRead) {
  test::TempDir dir;
  dir.write("p.json", small_provenance());
  const std::string landmark =
      R"({"name": "mag turn peak at", "column": "magnetic", "table_row": "Fig.", "error_metric": "by_kind.turn90.peak_at_mm",
                   "paper": 400, "unit": "mm", "why": "where the corner error peaks"})";
  std::string longer;
  for (const char* m : {"max_abs_mm", "samples"}) {
    longer +=
        R"(, {"name": "mag turn )" + std::string(m) +
        R"(, longer", "column": "magnetic", "table_row": "Fig.", "error_metric": "by_kind.turn90.)" + m +
        R"(", "paper": 9, "why": "w", "window": {"turn_before_mm": 50, "turn_after_mm": 520, "why": "to the next window"}},
      {"name": "mag turn )" +
        m + R"(, declared", "column": "magnetic", "table_row": "Fig.", "error_metric": "by_kind.turn90.)" + m +
        R"(", "paper": 9, "why": "w"})";
  }
  std::string text = small_spec();
  text.replace(text.find(landmark), landmark.size(), landmark + longer);
  const ValidationSpec spec = load_validation_spec(dir.write("v.json", text), paper_columns());
  const ValidationResult r = run_validation(spec, paper_columns(), 0, 0, 2, nullptr);
  ASSERT_EQ(r.cells.size(), 9u);
  EXPECT_EQ(r.cells[5].cell.name, "mag turn max_abs_mm, longer");
  for (const auto& set : r.sample_cells) {
    ASSERT_TRUE(set[5] && set[6] && set[7] && set[8]);
    EXPECT_GE(*set[5], *set[6]);
    EXPECT_GT(*set[7], *set[8] + 100) << "370 mm more of each of two corners, at 5 ms a sample";
  }
  EXPECT_GE(r.cells[5].nominal.median, r.cells[6].nominal.median);
  EXPECT_GT(r.cells[7].nominal.median, r.cells[8].nominal.median + 100);
  std::string on_a_cell =
      small_spec(R"(, {"name": "x", "column": "ir", "table_row": "t", "error_metric": "overall.rmse_mm", "paper": 1,
      "window": {"turn_before_mm": 50, "turn_after_mm": 520, "why": "w"}})");
  EXPECT_NE(load_error(on_a_cell).find("/cells/4/window: only a landmark"), std::string::npos) << load_error(on_a_cell);
  std::string no_why = small_spec();
  no_why.replace(
      no_why.find(landmark), landmark.size(),
      landmark +
          R"(, {"name": "y", "column": "magnetic", "table_row": "Fig.", "error_metric": "by_kind.turn90.max_abs_mm",
                   "paper": 9, "why": "w", "window": {"turn_before_mm": 50, "turn_after_mm": 520, "why": ""}})");
  EXPECT_NE(load_error(no_why).find("/landmarks/1/window/why"), std::string::npos) << load_error(no_why);
}

}  // namespace
}  // namespace magnav::experiments
