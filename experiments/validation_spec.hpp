// What `magnav validate` compares: the paper's Table I cells, each with its role (calibrated
// on it, predicted, or an input by construction), the landmarks of its figures no knob was
// fitted to, the priors of the parameters nobody measured, the provenance of every
// parameter (experiments/provenance.hpp), the model variants that test explanations of a
// miss, and the other conventions reported beside. Read from a JSON file
// (scenarios/validation/paper-validation.json).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/channel.hpp"
#include "analysis/metric_paths.hpp"
#include "core/region_rule.hpp"
#include "experiments/provenance.hpp"

namespace magnav::experiments {

// landmark: a figure's feature the paper describes (Fig. 9's overshoot, Fig. 10's damping),
// held out from every calibration and scored like a predicted cell.
enum class CellRole { calibrated, predicted, input, landmark };
const char* cell_role_name(CellRole r);

// A Table I column as the caller declares it: the scenario it is simulated from and the
// error channel it is scored on.
struct ValidationColumn {
  std::string key;       // "ir", "magnetic": how cells name it
  std::string name;      // as the paper heads it
  std::string scenario;  // scenario file
  Channel channel = Channel::truth;
};

// How the paper states a cell: a number, an upper bound ("< 1.1°"), a run status, or
// nothing (a dash in its table: the model's figure is reported without a comparison).
struct PaperValue {
  std::optional<double> value, upper_bound, lower_bound;
  std::string status;  // "track_lost", "completed"
  bool none = false;
};

struct ValidationCell {
  std::string name;       // "magnetic 90° turn max"
  std::string column;     // a ValidationColumn key
  std::string table_row;  // Table I's row name
  std::string metric;     // metrics.json path: under by_channel.<channel> when per_channel
  bool per_channel = true;
  std::string divide_by;  // "" or a second path (same prefix): the cell is metric / divide_by
  bool absolute = false;  // the cell is |value|
  PaperValue paper;
  // A status cell counts a run only when it also ended inside a region of this kind
  // ("light_zone": lost there, not at a corner); "" anywhere.
  std::string status_in_kind;
  // Whole-run figures, as Table I prints them: only over runs that completed.
  bool completed_runs_only = false;
  std::string unit;
  CellRole role = CellRole::predicted;
  std::string why;  // for calibrated and input cells: how
  // A landmark whose event outlasts the declared windows (a corner's decay) is read along
  // the regions this rule lays out, longer ones declared from the track's geometry.
  std::optional<RegionRule> window;
  // The metric (and divide_by) resolved to typed readings of a run's metrics when the spec
  // is read (analysis/metric_paths.hpp): per channel, [truth, estimated]; a run-wide cell
  // has the same reading at both. None for a status cell.
  std::optional<RunFigure> figure[2], divisor[2];
  const std::optional<RunFigure>& figure_on(Channel c) const { return figure[c == Channel::truth ? 0 : 1]; }
  const std::optional<RunFigure>& divisor_on(Channel c) const { return divisor[c == Channel::truth ? 0 : 1]; }
};

struct ValidationParameter {
  std::string path;       // a scenario field
  double lo = 0, hi = 0;  // uniform prior
  std::string source;
};

// A model variant: one explanation of a miss, as scenario values set before it is run,
// with its physical rationale. It goes through the same priors, windows and channels.
struct Hypothesis {
  std::string name, rationale;
  std::vector<std::pair<std::string, nlohmann::json>> patch;  // scenario path, value
  std::vector<std::string> columns;                           // the columns it patches (every column when empty)
  // Fitted parameters the variant sets by a rule blind to Table I (its rationale states the
  // rule): each leaves the count of calibrated knobs. No other fitted parameter may be patched.
  std::vector<std::string> rederived;
  // Priors it replaces (a re-derived parameter that is also sampled gets its rule's range).
  std::vector<ValidationParameter> priors;
  bool applies_to(const std::string& column) const;
};

struct WindowAlternative {
  std::string name;
  RegionRule rule;
};

struct ValidationSpec {
  std::string name, source;
  std::size_t samples = 1000;  // Latin hypercube parameter sets, one seed each
  std::size_t morris_trajectories = 10;
  int morris_levels = 4;
  uint64_t seed = 1;  // of the designs
  std::vector<ValidationParameter> parameters;
  Provenance provenance;              // every parameter's kind and source; the knobs fitted
  std::vector<ValidationCell> cells;  // Table I's cells, then the landmarks
  std::vector<Hypothesis> hypotheses;
  std::string default_rule;            // how the default variant is picked, as the spec words it
  std::size_t alternative_seeds = 25;  // the nominal parameters over this many seeds
  std::vector<WindowAlternative> windows;
};

// Reads and checks the file: every path a scenario field of every column's scenario, every
// prior inside the field's bounds, every cell naming a known column, at most three cells
// calibrated, every calibrated cell named by a fitted parameter, every hypothesis's patch
// a scenario value that leaves no fitted parameter moved. Throws InputError naming the file
// and JSON path.
ValidationSpec load_validation_spec(const std::string& path, const std::vector<ValidationColumn>& columns);

}  // namespace magnav::experiments
