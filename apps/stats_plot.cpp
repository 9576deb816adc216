#include "apps/stats_plot.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string_view>

#include "apps/frame_render.h"
#include "apps/line_chart.h"
#include "core/error.h"
#include "solvers/flip_step.h"

namespace tide {
namespace {

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

std::map<std::string, std::vector<double>> read_stats_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in)
    throw InputError(file.string() + ": cannot read (no such file? run `tide run` with --out " +
                     file.parent_path().string() + " first)");
  std::string line;
  if (!std::getline(in, line) || line.empty())
    throw InputError(file.string() + ":1: empty; expected a header line");
  const std::vector<std::string> header = split_commas(line);
  std::map<std::string, std::vector<double>> columns;
  for (const std::string& name : header) columns[name];
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const std::vector<std::string> cells = split_commas(line);
    if (cells.size() != header.size())
      throw InputError(file.string() + ":" + std::to_string(number) + ": " +
                       std::to_string(cells.size()) + " values; expected " +
                       std::to_string(header.size()) + " (one per header column)");
    for (std::size_t k = 0; k < cells.size(); ++k) {
      char* end = nullptr;
      const double v = std::strtod(cells[k].c_str(), &end);
      if (cells[k].empty() || *end != '\0')
        throw InputError(file.string() + ":" + std::to_string(number) + ": column " + header[k] +
                         ": '" + cells[k] + "' is not a number");
      columns[header[k]].push_back(v);
    }
  }
  return columns;
}

std::vector<LineChart> stats_charts(const std::map<std::string, std::vector<double>>& columns,
                                    const std::filesystem::path& source) {
  auto column = [&](const std::string& name) -> const std::vector<double>& {
    const auto it = columns.find(name);
    if (it == columns.end())
      throw InputError(source.string() + ": no column '" + name + "'; expected a stats.csv of "
                       "`tide run`");
    return it->second;
  };
  const std::vector<double>& time = column("time");
  const std::vector<double>& ke = column("kinetic_energy");
  const std::vector<double>& pe = column("potential_energy");
  const std::vector<double>& volume = column("fluid_volume");
  const std::size_t n = time.size();
  // Frame 0 is the initial state: no substeps, solves or wall time yet.
  auto after_first = [&](const std::vector<double>& v) {
    std::vector<double> out(v);
    if (!out.empty()) out[0] = NAN;
    return out;
  };
  std::vector<double> total(n);
  for (std::size_t i = 0; i < n; ++i) total[i] = ke[i] + pe[i];
  // Sources and drains change the volume on purpose, and a scene that starts empty has no volume
  // to compare with: the volume itself there, the drift from frame 0 otherwise.
  auto any_nonzero = [&](const std::string& name) {
    const auto it = columns.find(name);
    return it != columns.end() &&
           std::any_of(it->second.begin(), it->second.end(), [](double v) { return v != 0.0; });
  };
  const bool open_volume = volume.empty() || volume[0] == 0.0 ||
                           any_nonzero("particles_emitted") || any_nonzero("particles_drained");
  const std::string t = "simulated time [s]";
  std::vector<LineChart> charts;
  charts.push_back({"Energy", t, "J/m",
                    {{"kinetic", time, ke, series_colour(0)},
                     {"potential", time, pe, series_colour(1)},
                     {"total", time, total, series_colour(2)}}});
  if (open_volume) {
    charts.push_back({"Fluid volume", t, "m^2", {{"", time, volume, series_colour(0)}}});
  } else {
    std::vector<double> drift(n);
    for (std::size_t i = 0; i < n; ++i) drift[i] = 100.0 * (volume[i] / volume[0] - 1.0);
    charts.push_back({"Fluid volume drift", t, "% of frame 0", {{"", time, drift, series_colour(0)}}});
  }
  charts.push_back({"Substeps per frame", t, "substeps",
                    {{"", time, after_first(column("substeps")), series_colour(0)}}});
  charts.push_back({"Pressure iterations per frame", t, "iterations",
                    {{"", time, after_first(column("pressure_iterations")), series_colour(0)}}});
  charts.push_back({"Pressure residual (largest per frame)", t, "||b-Ax|| / ||b||",
                    {{"", time, after_first(column("pressure_residual")), series_colour(3)}},
                    /*log_y=*/true});
  LineChart stages{"Wall time per stage", t, "ms per frame", {}};
  std::map<std::string_view, double> stage_total;
  double all_stages = 0.0;
  for (std::string_view stage : kStageNames) {
    const auto it = columns.find("ms_" + std::string(stage));
    if (it == columns.end()) continue;
    for (double v : it->second) stage_total[stage] += v;
    all_stages += stage_total[stage];
  }
  // Each stage with at least 1% of the run's stage time is a line; the others that did some
  // work are summed into one line, so that nothing measured is left off the panel. Stages that
  // did none (viscosity 0, no colliders) are left out.
  std::vector<double> others(n, 0.0);
  int other_count = 0;
  for (std::string_view stage : kStageNames) {
    if (!(stage_total[stage] > 0.0)) continue;
    const std::vector<double>& ms = columns.at("ms_" + std::string(stage));
    if (stage_total[stage] >= 0.01 * all_stages) {
      stages.series.push_back({std::string(stage), time, after_first(ms),
                               series_colour(static_cast<int>(stages.series.size()))});
    } else {
      for (std::size_t i = 0; i < n && i < ms.size(); ++i) others[i] += ms[i];
      ++other_count;
    }
  }
  if (other_count > 0)
    stages.series.push_back({std::to_string(other_count) + " other stages (< 1% each)", time,
                             after_first(others),
                             series_colour(static_cast<int>(stages.series.size()))});
  charts.push_back(stages);
  // Every panel over the run's whole time, frame 0 included where a panel has no point there.
  if (n > 0)
    for (LineChart& chart : charts) {
      chart.x_from = time.front();
      chart.x_to = time.back();
    }
  return charts;
}

Image plot_stats(const std::map<std::string, std::vector<double>>& columns,
                 const std::filesystem::path& source, int width) {
  const std::vector<LineChart> charts = stats_charts(columns, source);

  const int s = std::max(1, static_cast<int>(std::lround(width / 600.0)));
  const int columns_per_row = 2, rows = 3;
  const int height = static_cast<int>(std::lround(0.9 * width));
  Image image(width, height, kPageColour);
  const double pw = static_cast<double>(width) / columns_per_row;
  const double ph = static_cast<double>(height) / rows;
  for (std::size_t k = 0; k < charts.size(); ++k) {
    const double x0 = pw * static_cast<double>(k % columns_per_row);
    const double y0 = ph * static_cast<double>(k / columns_per_row);
    draw_line_chart(image, {x0, y0, x0 + pw, y0 + ph}, charts[k], s);
  }
  return image;
}

}  // namespace tide
