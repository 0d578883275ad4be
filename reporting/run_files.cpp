#include "reporting/run_files.hpp"

#include "analysis/metrics_json.hpp"
#include "core/atomic_file.hpp"

namespace magnav {

void write_run_files(const std::string& out, const std::vector<std::string>& dirs, const std::vector<RunMetrics>& runs,
                     const std::vector<RunInputs>& inputs, const ResultsTable& table) {
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const nlohmann::json j = metrics_to_json(runs[i], inputs[i]);
    write_file_atomically(dirs[i] + "/metrics.json", j.dump(2) + "\n");
    write_file_atomically(dirs[i] + "/regions.md", regions_to_markdown(runs[i]));
    write_file_atomically(dirs[i] + "/regions.csv", regions_to_csv(runs[i]));
  }
  write_file_atomically(out + "/table1.md", table_to_markdown(table));
  write_file_atomically(out + "/table1.csv", table_to_csv(table));
  write_file_atomically(out + "/table1.tex", table_to_latex(table));
}

}  // namespace magnav
