#include "apps/axis_ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tide {

AxisTicks nice_ticks(double lo, double hi, int target) {
  AxisTicks ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) {
    if (std::isfinite(lo)) ticks.values = {lo};
    return ticks;
  }
  const double rough = (hi - lo) / std::max(1, target - 1);
  const double decade = std::pow(10.0, std::floor(std::log10(rough)));
  const double f = rough / decade;
  ticks.step = (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * decade;
  const double eps = 1e-9 * ticks.step;
  for (double k = std::ceil((lo - eps) / ticks.step); k * ticks.step <= hi + eps; k += 1.0) {
    const double v = k * ticks.step;
    ticks.values.push_back(std::abs(v) < eps ? 0.0 : v);
  }
  return ticks;
}

std::string tick_label(double value, double step) {
  char text[32];
  const double a = std::abs(value);
  if ((step > 0.0 && step < 1e-3) || a >= 1e5) {
    std::snprintf(text, sizeof(text), "%.0e", value);
    // %.0e rounds 2.5e-05 to 2e-05: use one decimal when the mantissa needs it.
    if (a > 0.0 && std::abs(std::stod(text) - value) > 1e-9 * a)
      std::snprintf(text, sizeof(text), "%.1e", value);
    return text;
  }
  const int decimals = step > 0.0 ? std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)))
                                  : 2;
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

std::vector<double> decade_ticks(double lo, double hi) {
  std::vector<double> out;
  if (!(lo > 0.0) || !(hi >= lo)) return out;
  for (int e = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
       e <= static_cast<int>(std::floor(std::log10(hi) + 1e-9)); ++e)
    out.push_back(std::pow(10.0, e));
  return out;
}

}  // namespace tide
