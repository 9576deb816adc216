// tide plot's panels (apps/stats_plot.h, stats_charts) from hand-made stats.csv columns: the
// volume panel shows the drift from frame 0 for a closed run, and the volume itself where
// sources or drains change it on purpose or the run starts empty (a drift from 0 is undefined);
// every panel spans the same time.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "apps/line_chart.h"
#include "apps/stats_plot.h"

namespace tide {
namespace {

using Columns = std::map<std::string, std::vector<double>>;

Columns three_frames(std::vector<double> volume) {
  return {{"time", {0.0, 0.1, 0.2}},
          {"kinetic_energy", {0.0, 1.0, 2.0}},
          {"potential_energy", {3.0, 2.0, 1.0}},
          {"fluid_volume", volume},
          {"substeps", {0, 2, 3}},
          {"pressure_iterations", {0, 10, 12}},
          {"pressure_residual", {0.0, 1e-7, 2e-7}},
          {"particles_emitted", {0, 0, 0}},
          {"particles_drained", {0, 0, 0}}};
}

TEST(StatsCharts, AClosedRunShowsTheVolumeDriftInPercent) {
  const std::vector<LineChart> charts = stats_charts(three_frames({0.5, 0.51, 0.49}), "s.csv");
  ASSERT_EQ(charts.size(), 6u);
  EXPECT_EQ(charts[1].title, "Fluid volume drift");
  EXPECT_EQ(charts[1].y_label, "% of frame 0");
  const std::vector<double>& y = charts[1].series.at(0).y;
  EXPECT_DOUBLE_EQ(y[0], 0.0);
  EXPECT_NEAR(y[1], 2.0, 1e-12);
  EXPECT_NEAR(y[2], -2.0, 1e-12);
}

TEST(StatsCharts, SourcesDrainsOrAnEmptyStartShowTheVolumeItself) {
  Columns emitting = three_frames({0.5, 0.6, 0.7});
  emitting["particles_emitted"] = {0, 40, 40};
  Columns draining = three_frames({0.5, 0.45, 0.4});
  draining["particles_drained"] = {0, 0, 20};
  const Columns filling = three_frames({0.0, 0.01, 0.02});  // jet_fill: empty at frame 0
  for (const Columns& columns : {emitting, draining, filling}) {
    const std::vector<LineChart> charts = stats_charts(columns, "s.csv");
    EXPECT_EQ(charts[1].title, "Fluid volume");
    EXPECT_EQ(charts[1].y_label, "m^2");
    EXPECT_EQ(charts[1].series.at(0).y, columns.at("fluid_volume"));
  }
}

// Frame 0 has no substeps, solves or stage times (those panels have no point there): every
// panel's x axis still spans the run from frame 0, as the energy's and the volume's do.
TEST(StatsCharts, EveryPanelSharesTheRunsTimeAxis) {
  Columns columns = three_frames({0.5, 0.51, 0.49});
  columns["ms_pressure"] = {0.0, 3.0, 4.0};
  const std::vector<LineChart> charts = stats_charts(columns, "s.csv");
  ASSERT_EQ(charts.size(), 6u);
  ASSERT_TRUE(std::isnan(charts[2].series.at(0).y[0]));  // substeps: none at frame 0
  const PixelRect panel{0.0, 0.0, 600.0, 360.0};
  const ChartLayout energy = layout_line_chart(panel, charts[0], 2);
  EXPECT_DOUBLE_EQ(energy.x_lo, 0.0);
  for (const LineChart& chart : charts) {
    const ChartLayout layout = layout_line_chart(panel, chart, 2);
    ASSERT_TRUE(layout.has_data) << chart.title;
    EXPECT_DOUBLE_EQ(layout.x_lo, energy.x_lo) << chart.title;
    EXPECT_DOUBLE_EQ(layout.x_hi, energy.x_hi) << chart.title;
    EXPECT_EQ(layout.x_ticks, energy.x_ticks) << chart.title;
  }
}

// A line per stage with at least 1% of the stage time, the rest that did any work summed into
// one line (named with their number), a stage that did none left out.
TEST(StatsCharts, SmallStagesAreSummedIntoOneLineNotDropped) {
  Columns columns = three_frames({0.5, 0.51, 0.49});
  columns["ms_pressure"] = {0.0, 300.0, 400.0};      // 698 of 705 ms
  columns["ms_advection"] = {0.0, 2.0, 3.0};         // 0.7%
  columns["ms_forces"] = {0.0, 1.0, 1.0};            // 0.3%
  columns["ms_viscosity"] = {0.0, 0.0, 0.0};         // no work
  const std::vector<LineChart> charts = stats_charts(columns, "s.csv");
  const LineChart& stages = charts.back();
  ASSERT_EQ(stages.series.size(), 2u);
  EXPECT_EQ(stages.series[0].name, "pressure");
  EXPECT_EQ(stages.series[1].name, "2 other stages (< 1% each)");
  EXPECT_TRUE(std::isnan(stages.series[1].y[0]));
  EXPECT_EQ(stages.series[1].y[1], 3.0);
  EXPECT_EQ(stages.series[1].y[2], 4.0);
}

TEST(StatsCharts, AMissingColumnIsNamed) {
  Columns columns = three_frames({0.5, 0.5, 0.5});
  columns.erase("fluid_volume");
  try {
    stats_charts(columns, "run/stats.csv");
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("run/stats.csv: no column 'fluid_volume'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tide
