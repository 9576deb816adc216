#include "apps/validation/martin_moyce.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/error.h"

namespace tide::validation {

MartinMoyceData load_martin_moyce(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open the Martin & Moyce reference data");
  MartinMoyceData d;
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line != "quantity,T,value")
        throw InputError(file + ":" + std::to_string(number) + ":1: expected the header quantity,T,value");
      header = true;
      continue;
    }
    std::istringstream row(line);
    std::string quantity, t, v;
    std::getline(row, quantity, ',');
    std::getline(row, t, ',');
    std::getline(row, v, ',');
    try {
      const double T = std::stod(t), value = std::stod(v);
      if (quantity == "front") {
        d.front_T.push_back(T), d.front_Z.push_back(value);
      } else if (quantity == "height") {
        d.height_T.push_back(T), d.height_H.push_back(value);
      } else {
        throw InputError(file + ":" + std::to_string(number) + ":1: quantity '" + quantity +
                         "': expected front or height");
      }
    } catch (const std::logic_error&) {
      throw InputError(file + ":" + std::to_string(number) + ":1: expected quantity,T,value numbers");
    }
  }
  if (d.front_T.empty() || d.height_T.empty())
    throw InputError(file + ": no front or no height points");
  return d;
}

namespace {

// Length [m] of the run of occupied bins starting at bin 0: the last occupied bin before the
// first two consecutive empty ones, as an index (-1 when bin 0 and 1 are empty).
int connected_run_end(const std::vector<int>& count) {
  int last = -1, empty = 0;
  for (int i = 0; i < static_cast<int>(count.size()); ++i) {
    if (count[i] > 0) {
      last = i, empty = 0;
    } else if (++empty >= 2) {
      break;
    }
  }
  return last;
}

}  // namespace

double connected_front(const Particles& p, double floor, double band, double h) {
  double x_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) x_max = std::max(x_max, p.position[i].x());
  std::vector<int> count(static_cast<std::size_t>(x_max / h) + 2, 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.position[i].y() < floor + band) ++count[static_cast<std::size_t>(std::max(0.0, p.position[i].x()) / h)];
  const int end = connected_run_end(count);
  double front = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& x = p.position[i];
    if (x.y() < floor + band && static_cast<int>(std::max(0.0, x.x()) / h) <= end)
      front = std::max(front, x.x());
  }
  return front;
}

double connected_height(const Particles& p, double wall, double floor, double h) {
  double y_max = floor;
  for (std::size_t i = 0; i < p.size(); ++i) y_max = std::max(y_max, p.position[i].y());
  std::vector<int> count(static_cast<std::size_t>((y_max - floor) / h) + 2, 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.position[i].x() < wall + h)
      ++count[static_cast<std::size_t>(std::max(0.0, p.position[i].y() - floor) / h)];
  const int end = connected_run_end(count);
  double top = floor;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& x = p.position[i];
    if (x.x() < wall + h && static_cast<int>(std::max(0.0, x.y() - floor) / h) <= end)
      top = std::max(top, x.y());
  }
  return top;
}

MartinMoyceErrors martin_moyce_errors(const MartinMoyceData& data, const std::vector<double>& T,
                                      const std::vector<double>& Z, const std::vector<double>& H,
                                      double shift) {
  MartinMoyceErrors e;
  const double t_end = T.back();
  for (std::size_t i = 0; i < data.front_T.size(); ++i) {
    const double t = data.front_T[i];
    if (t < 1.0 || t > 3.0 || t - shift > t_end) continue;
    e.front = std::max(e.front, std::abs(interpolate(T, Z, t - shift) - data.front_Z[i]) / data.front_Z[i]);
  }
  for (std::size_t i = 0; i < data.height_T.size(); ++i) {
    const double t = data.height_T[i];
    if (t > 3.0 || t - shift > t_end) continue;
    e.height = std::max(e.height, std::abs(interpolate(T, H, t - shift) - data.height_H[i]) / data.height_H[i]);
  }
  e.ritter = -1e300;
  for (std::size_t k = 0; k < T.size(); ++k) e.ritter = std::max(e.ritter, Z[k] - (1.0 + 2.0 * T[k] + 0.1));
  return e;
}

double martin_moyce_time_shift() {
  // The experiment's column was not freed at its T = 0 (a waxed-paper diaphragm burnt through;
  // its times are normalised at Z = 1.44, martin_moyce_normalised_shift), so comparisons shift
  // the simulated time (Lethe's Martin & Moyce example adds 0.175 in its unit t sqrt(2 g / a),
  // 0.12 in ours). One fixed value, not fitted per run (the runs report the best shift in
  // [0, 0.2] and the experiment's own normalisation beside it):
  return 0.1;
}

double martin_moyce_early_shift(const MartinMoyceData& data, const std::vector<double>& T,
                                const std::vector<double>& Z) {
  if (T.empty() || T.size() != Z.size())
    throw std::invalid_argument("martin_moyce_early_shift: no run, or T and Z of different lengths");
  constexpr int kSteps = 200;  // shifts -0.5, -0.495, ..., 0.5
  int best_k = -1;
  double best = 1e300;
  for (int k = 0; k <= kSteps; ++k) {
    const double s = -0.5 + 0.005 * k;
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < data.front_T.size(); ++i) {
      const double t = data.front_T[i];
      if (t >= 1.0 || t - s < T.front() || t - s > T.back()) continue;
      const double e = (interpolate(T, Z, t - s) - data.front_Z[i]) / data.front_Z[i];
      sum += e * e, ++n;
    }
    if (n > 0 && sum / n < best) best = sum / n, best_k = k;
  }
  if (best_k < 0) throw std::invalid_argument("martin_moyce_early_shift: no points before T = 1 in the run");
  // At an end of the range the fit has no minimum inside it: no shift to report.
  if (best_k == 0 || best_k == kSteps) return std::numeric_limits<double>::quiet_NaN();
  return -0.5 + 0.005 * best_k;
}

namespace {

// The first t at which the piecewise-linear curve (t, z) reaches z0; NaN when it never does or
// already has at its first sample.
double first_time_at(const std::vector<double>& t, const std::vector<double>& z, double z0) {
  for (std::size_t k = 1; k < t.size() && k < z.size(); ++k)
    if (z[k] >= z0) {
      if (z[k - 1] >= z0) break;
      return t[k - 1] + (z0 - z[k - 1]) * (t[k] - t[k - 1]) / (z[k] - z[k - 1]);
    }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

double martin_moyce_normalised_shift(const MartinMoyceData& data, const std::vector<double>& T,
                                     const std::vector<double>& Z) {
  if (T.empty() || T.size() != Z.size())
    throw std::invalid_argument("martin_moyce_normalised_shift: no run, or T and Z of different lengths");
  // The data's own point at Z = 1.44 (0.80); interpolated so that a data set without it works.
  std::vector<double> fT = {0.0}, fZ = {1.0};
  fT.insert(fT.end(), data.front_T.begin(), data.front_T.end());
  fZ.insert(fZ.end(), data.front_Z.begin(), data.front_Z.end());
  return first_time_at(fT, fZ, kMartinMoyceNormalisedZ) - first_time_at(T, Z, kMartinMoyceNormalisedZ);
}

double front_speed(const std::vector<double>& T, const std::vector<double>& Z, double t0, double t1) {
  std::vector<double> t, z;
  for (std::size_t k = 0; k < T.size() && k < Z.size(); ++k)
    if (T[k] >= t0 && T[k] <= t1) t.push_back(T[k]), z.push_back(Z[k]);
  if (t.size() < 2 || t.front() == t.back())
    throw std::invalid_argument("front_speed: fewer than two distinct samples in the interval");
  return fitted_slope(t, z);
}

std::vector<std::string> martin_moyce_free_slip() {
  return {"fluid.viscosity=0",         "boundary.left.slip=free", "boundary.right.slip=free",
          "boundary.bottom.slip=free", "boundary.top.slip=free"};
}

std::vector<std::string> martin_moyce_wall_law_floor() { return {"boundary.bottom.slip=wall_law"}; }

CaseRun run_martin_moyce(const std::string& source_dir, const CaseSettings& settings) {
  const int per_a = settings.resolution > 0 ? settings.resolution : 32;
  const SceneConfig config = case_scene(source_dir, "martin_moyce", settings,
                                        {"domain.resolution=[" + std::to_string(8 * per_a) + "," +
                                         std::to_string(2 * per_a) + "]"});
  const MartinMoyceData data = load_martin_moyce(source_dir + "/tests/data/martin_moyce_1952_square.csv");
  const Box2 column = *config.fluid_regions.at(0).shape.bounds();
  const double a = column.max.x() - column.min.x();  // the column's side
  const double g = config.step.gravity.norm();
  const double t_unit = std::sqrt(a / g);
  Simulation sim(config);
  const double h = sim.grid().min_cell_size();
  const double floor = sim.grid().domain().min.y(), wall = sim.grid().domain().min.x();
  const double band = std::max(0.1 * a, 2.0 * h);
  std::vector<double> T, Z, H;
  CaseRun run;
  run_frames(sim, config.time.frames, [&](const Simulation& s) {
    const Particles& p = s.state().particles;
    T.push_back(s.state().time / t_unit);
    Z.push_back((connected_front(p, floor, band, h) - wall) / a);
    H.push_back((connected_height(p, wall, floor, h) - floor) / a);
  }, run);
  const double shift = martin_moyce_time_shift();
  const MartinMoyceErrors e = martin_moyce_errors(data, T, Z, H, shift);
  double best_shift = 0.0, best_front = 1e300;
  for (int k = 0; k <= 20; ++k) {
    const double s = kMartinMoyceTimeShiftMax * k / 20.0;
    const double f = martin_moyce_errors(data, T, Z, H, s).front;
    if (f < best_front) best_front = f, best_shift = s;
  }
  const double early_shift = martin_moyce_early_shift(data, T, Z);
  const double normalised_shift = martin_moyce_normalised_shift(data, T, Z);
  const auto front_error_at = [&](double s) {
    return std::isnan(s) ? s : martin_moyce_errors(data, T, Z, H, s).front;
  };
  std::vector<double> Ts(T.size());
  for (std::size_t i = 0; i < T.size(); ++i) Ts[i] = T[i] + shift;
  const double speed_t0 = 2.07, speed_t1 = 3.04;  // the data's points from T = 2.07 to 3.04
  run.error = std::max(e.front, e.height);
  run.measures = {{"front_error", e.front},
                  {"height_error", e.height},
                  {"ritter_margin", e.ritter},
                  {"time_shift", shift},
                  {"best_shift", best_shift},
                  {"front_error_best_shift", best_front},
                  {"early_shift", early_shift},
                  {"front_error_early_shift", front_error_at(early_shift)},
                  {"normalised_shift", normalised_shift},
                  {"front_error_normalised", front_error_at(normalised_shift)},
                  {"front_speed", front_speed(Ts, Z, speed_t0, speed_t1)},
                  {"front_speed_exp", front_speed(data.front_T, data.front_Z, speed_t0, speed_t1)}};
  run.series = {{"Z", Ts, Z}, {"H", Ts, H}, {"Z_exp", data.front_T, data.front_Z},
                {"H_exp", data.height_T, data.height_H}};
  return run;
}

}  // namespace tide::validation
