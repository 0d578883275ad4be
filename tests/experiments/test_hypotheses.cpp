// Model variants through the validation: the rule that picks the default, the helpers that
// score a band against the paper, and a small run in which a variant's physics shows.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "experiments/hypotheses.hpp"
#include "experiments/validation_spec.hpp"
#include "tests/support/test_support.hpp"

namespace magnav::experiments {
namespace {

CellBand band(double p05, double median, double p95) {
  CellBand b;
  b.runs = 10;
  b.p05 = p05, b.median = median, b.p95 = p95;
  return b;
}

ValidationCell cell_with(double paper) {
  ValidationCell c;
  c.paper.value = paper;
  return c;
}

TEST(Hypotheses, APaperValueAgreesOnlyInsideTheBandAndABoundOnTheMediansSide) {
  EXPECT_TRUE(paper_inside(cell_with(5.0), band(4.6, 5.8, 9.9)));
  EXPECT_TRUE(paper_inside(cell_with(5.0), band(5.0, 5.8, 9.9))) << "the band's ends count as inside";
  EXPECT_FALSE(paper_inside(cell_with(5.0), band(9.9, 11.9, 20.0)));
  EXPECT_FALSE(paper_inside(cell_with(5.0), band(2.0, 3.0, 4.99)));
  ValidationCell below;
  below.paper.upper_bound = 2.0;
  EXPECT_TRUE(paper_inside(below, band(0.7, 1.1, 2.6))) << "a bound is judged at the median";
  EXPECT_FALSE(paper_inside(below, band(1.7, 2.2, 2.6)));
  ValidationCell above;
  above.paper.lower_bound = 1.0;
  EXPECT_TRUE(paper_inside(above, band(0.5, 3.6, 4.6)));
  EXPECT_FALSE(paper_inside(above, band(0.5, 0.9, 4.6)));
  ValidationCell none;
  none.paper.none = true;
  EXPECT_FALSE(paper_inside(none, band(1, 2, 3))) << "no paper value never agrees";
  EXPECT_FALSE(paper_inside(cell_with(2.0), CellBand{})) << "no runs never agree";
}

TEST(Hypotheses, ABandIsWideBeyondThirtyPerCentEitherSideOfItsMedian) {
  EXPECT_FALSE(band_is_wide(band(7.0, 10.0, 13.0)));
  EXPECT_TRUE(band_is_wide(band(6.9, 10.0, 13.0)));
  EXPECT_TRUE(band_is_wide(band(7.0, 10.0, 13.1)));
  EXPECT_TRUE(band_is_wide(band(-13.5, -10.0, -6.0))) << "the median's magnitude sets the scale";
  CellBand share = band(0, 0.5, 1);
  share.share = 0.5;
  EXPECT_FALSE(band_is_wide(share)) << "a status share has no band";
}

VariantResult variant(std::size_t predicted_inside, std::size_t landmarks_inside) {
  VariantResult v;
  v.predicted = 6, v.predicted_inside = predicted_inside;
  v.landmarks = 3, v.landmarks_inside = landmarks_inside;
  return v;
}

TEST(Hypotheses, TheRulePicksMostCellsThenMostLandmarksThenTheEarlier) {
  EXPECT_EQ(pick_default_variant({variant(3, 3), variant(5, 0), variant(4, 3)}), 1u);
  EXPECT_EQ(pick_default_variant({variant(3, 1), variant(5, 2), variant(5, 3)}), 2u) << "landmarks break a tie";
  EXPECT_EQ(pick_default_variant({variant(5, 3), variant(5, 3)}), 0u) << "a full tie keeps the earlier: the baseline";
  EXPECT_EQ(pick_default_variant({variant(2, 0)}), 0u);
}

// A knob leaves the count only when every parameter of it is re-derived.
TEST(Hypotheses, AKnobLeavesTheCountOnlyWhenAllItsParametersAreRederived) {
  Provenance p;
  const auto fitted = [](const std::string& path, const std::string& knob) {
    ParameterSource s;
    s.path = path, s.kind = ParameterKind::fitted, s.knob = knob;
    return s;
  };
  p.parameters = {fitted("a", "a"), fitted("b1", "spacing"), fitted("b2", "spacing"), fitted("c", "c")};
  ParameterSource sourced;
  sourced.path = "d";
  p.parameters.push_back(sourced);
  EXPECT_EQ(p.fitted_knobs().size(), 3u);
  EXPECT_EQ(knobs_kept(p, nullptr), 3u);
  Hypothesis h;
  EXPECT_EQ(knobs_kept(p, &h), 3u);
  h.rederived = {"b1"};
  EXPECT_EQ(knobs_kept(p, &h), 3u) << "half a knob is still a knob";
  h.rederived = {"b1", "b2", "a"};
  EXPECT_EQ(knobs_kept(p, &h), 1u);
}

// The printed E_pos over raw SS49E voltages: every weight carries the Vcc/2 null, so the
// logged deviation is compressed toward the array's centre; the robot (steering on the
// calibrated estimate) drives the same, so its physical error does not move.
TEST(Hypotheses, LoggingThePrintedFormulaShrinksTheLoggedErrorNotThePhysicalOne) {
  test::TempDir dir;
  dir.write("p.json", R"({"parameters": [{"path": "robot.plant.com_height_m", "kind": "estimate", "source": "s"}]})");
  const std::string spec_text = R"({"samples": 3, "morris": {"trajectories": 2, "levels": 4}, "seed": 1,
    "cells": [
      {"name": "est turn", "column": "magnetic", "table_row": "t", "error_metric": "by_kind.turn90.max_abs_mm", "paper": 5},
      {"name": "true turn", "column": "magnetic", "table_row": "t", "run_metric": "by_channel.true.by_kind.turn90.max_abs_mm", "paper": 5}],
    "landmarks": [], "provenance": "p.json", "default_rule": "r",
    "hypotheses": [{"name": "logged", "rationale": "the printed formula in the log", "columns": ["magnetic"],
                    "patch": {"robot.firmware.hall.logged": "raw"}}],
    "parameters": [{"path": "robot.plant.com_height_m", "uniform": [0.04, 0.05], "source": "s"}],
    "alternatives": {"seeds": 1}})";
  const std::vector<ValidationColumn> columns = {
      {"magnetic", "magnetic", test::source_path("scenarios/paper-magnetic.json"), Channel::estimated}};
  const ValidationSpec spec = load_validation_spec(dir.write("v.json", spec_text), columns);
  const ValidationResult base = run_validation(spec, columns, 0, 0, 2, nullptr);
  const HypothesesResult h = run_hypotheses(spec, columns, base, 0, 2, nullptr);
  ASSERT_EQ(h.variants.size(), 2u);
  EXPECT_EQ(h.variants[0].name, "baseline");
  EXPECT_FALSE(h.variants[1].applied) << "the scenario logs the steering estimate";
  const CellBand &est0 = h.variants[0].cells[0].band, &est1 = h.variants[1].cells[0].band;
  const CellBand &true0 = h.variants[0].cells[1].band, &true1 = h.variants[1].cells[1].band;
  EXPECT_LT(est1.median, est0.median / 5) << "the null in every weight compresses the logged position";
  EXPECT_DOUBLE_EQ(true1.median, true0.median) << "the robot steers as before";
  const nlohmann::json j = hypotheses_to_json(spec, h);
  EXPECT_EQ(j["hypotheses"][1]["patch"]["robot.firmware.hall.logged"], "raw");
  for (const char* key : {"name", "column", "median", "p05", "p95", "inside"})
    EXPECT_TRUE(j["hypotheses"][1]["cells"][0].contains(key)) << key;
}

}  // namespace
}  // namespace magnav::experiments
