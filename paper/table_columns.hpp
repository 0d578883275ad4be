// The columns of the paper's Table I: the scenario each is simulated from, the name the
// paper gives it and the error it is scored on. The channels are declared from the paper's
// text, not chosen after the results: only the IR deviations were measured physically, so
// its magnetic figures can only be the robot's own position estimate (E_pos in its
// telemetry). The other channel stays in each run's metrics.json and in the validation's
// alternatives.
#pragma once

#include <array>

#include "analysis/channel.hpp"

namespace magnav::paper {

struct TableColumn {
  const char* key;       // how validation cells name it
  const char* name;      // as the paper heads the column
  const char* scenario;  // file under scenarios/
  Channel channel;       // the error it is scored on
};

inline constexpr std::array<TableColumn, 2> kTableColumns = {{
    {"ir", "IR Optical (Control)", "paper-ir.json", Channel::truth},
    {"magnetic", "Magnetic (Proposed)", "paper-magnetic.json", Channel::estimated},
}};

}  // namespace magnav::paper
