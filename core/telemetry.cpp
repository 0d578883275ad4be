#include "core/telemetry.hpp"

namespace magnav {

int TelemetryTable::find(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

const Column<double>* TelemetryTable::column(std::string_view name) const {
  int i = find(name);
  return i < 0 ? nullptr : &columns[static_cast<std::size_t>(i)];
}

int TelemetryView::find(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

const double* TelemetryView::column(TelemetryColumn c) const {
  const int i = find(telemetry_column_name(c));
  return i < 0 ? nullptr : columns[static_cast<std::size_t>(i)].data();
}

TelemetryView TelemetryView::of(const TelemetryTable& t) {
  TelemetryView v;
  v.names = t.names;
  v.source_columns = t.source_columns;
  for (const Column<double>& c : t.columns) v.columns.emplace_back(c);
  return v;
}

std::string found_columns_text(const std::vector<std::string>& source_columns, const std::vector<std::string>& names) {
  const std::vector<std::string>& found = source_columns.empty() ? names : source_columns;
  if (found.empty()) return "found no columns";
  std::string out = "found ";
  for (std::size_t i = 0; i < found.size(); ++i) out += (i ? ", " : "") + found[i];
  return out;
}

int TelemetryTable::add_column(std::string_view name) {
  if (int i = find(name); i >= 0) return i;
  names.emplace_back(name);
  columns.emplace_back(rows(), 0.0);
  return static_cast<int>(names.size()) - 1;
}

namespace {

constexpr double kDegPerRad = 57.29577951308232, kRadPerDeg = 0.017453292519943295;

constexpr TelemetryUnitVariant kUnitVariants[] = {
    {"t_ms", TelemetryColumn::t_s, 1e-3},
    {"s_odom_m", TelemetryColumn::s_odom_mm, 1e3},
    // A log sampled by distance often names its distance travelled plainly.
    {"s_mm", TelemetryColumn::s_odom_mm, 1.0},
    {"s_m", TelemetryColumn::s_odom_mm, 1e3},
    {"x_m", TelemetryColumn::x_mm, 1e3},
    {"y_m", TelemetryColumn::y_mm, 1e3},
    {"sx_m", TelemetryColumn::sx_mm, 1e3},
    {"sy_m", TelemetryColumn::sy_mm, 1e3},
    {"e_true_m", TelemetryColumn::e_true_mm, 1e3},
    {"e_est_m", TelemetryColumn::e_est_mm, 1e3},
    {"heading_deg", TelemetryColumn::heading_rad, kRadPerDeg},
    {"pitch_rad", TelemetryColumn::pitch_deg, kDegPerRad},
    {"pitch_true_rad", TelemetryColumn::pitch_true_deg, kDegPerRad},
};

}  // namespace

std::span<const TelemetryUnitVariant> telemetry_unit_variants() { return kUnitVariants; }

}  // namespace magnav
