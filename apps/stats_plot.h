#pragma once
// `tide plot DIR`: the run's stats.csv as one PNG of six panels against simulated time: kinetic,
// potential and total energy; fluid volume drift (or volume); substeps per frame; pressure iterations per
// frame; the largest relative pressure residual (log); wall time per stage.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "apps/image.h"
#include "apps/line_chart.h"

namespace tide {

// stats.csv as columns by header name. Throws InputError naming the file (and line) when it is
// missing, empty, or has a row whose length or numbers do not match the header.
std::map<std::string, std::vector<double>> read_stats_csv(const std::filesystem::path& file);

// The six panels' charts, in reading order. The second is the fluid volume's drift from frame 0
// in percent, or the volume itself [m^2] when the run has sources or drains or starts empty.
std::vector<LineChart> stats_charts(const std::map<std::string, std::vector<double>>& columns,
                                    const std::filesystem::path& source);

// The six panels, `width` px wide (the height is 0.9 width). Throws InputError naming the file
// when a column the plot needs is absent.
Image plot_stats(const std::map<std::string, std::vector<double>>& columns,
                 const std::filesystem::path& source, int width);

}  // namespace tide
