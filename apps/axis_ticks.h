#pragma once
// "Nice" axis ticks (1, 2 or 5 times a power of ten; Heckbert 1990, "Nice numbers for graph
// labels") and their labels, for the colour bar of rendered frames and the axes of plots.

#include <string>
#include <vector>

namespace tide {

struct AxisTicks {
  double step = 0.0;            // spacing of the ticks
  std::vector<double> values;   // ticks within [lo, hi], increasing
};

// About `target` ticks (at least 2 when hi > lo) at multiples of a nice step within [lo, hi].
AxisTicks nice_ticks(double lo, double hi, int target);

// The label of tick `value` with as many decimals as `step` needs ("0.25", "3", "1e-06" for
// steps below 1e-3 or ticks at or beyond 1e5).
std::string tick_label(double value, double step);

// Ticks at the powers of ten within [lo, hi] (both > 0), for logarithmic axes.
std::vector<double> decade_ticks(double lo, double hi);

}  // namespace tide
