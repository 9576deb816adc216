// PIC, FLIP and APIC on a rigidly rotating liquid in a free-slip circular container (inviscid,
// no gravity; tests/scenes/rotating_container.yaml): an exact steady state of the Euler
// equations, so every loss of angular momentum about the centre is the scheme's.
//
// Angular momentum: transfer/angular_momentum.h (x_p x m v_p, plus the affine term under APIC).
// Energy: the particles' kinetic energy (stats.csv's kinetic_energy).
//
// The 200 x 200, 5-revolution comparison is the `slow` test. With the environment variable
// TIDE_TRANSFER_STUDY_CSV set, either test also writes every frame of its three runs there
// (what apps/docs/make_transfer_figure.sh plots for the README).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "apps/scene_config.h"
#include "apps/simulation.h"
#include "record_number.h"
#include "scenes/velocity_noise.h"
#include "solvers/substep.h"
#include "transfer/angular_momentum.h"

namespace tide {
namespace {

const Vec2 kCentre(0.5, 0.5);

struct Sample {
  double time, kinetic_energy, angular_momentum;
};

struct RotationRun {
  std::string scheme;
  std::vector<Sample> samples;  // frame 0 first
  // testing::velocity_noise at each quarter revolution, averaged. The exact solution, a rigid
  // rotation, is affine: every bit of this is spurious velocity.
  double mean_noise = 0.0;
  double final_ratio() const {
    return samples.back().angular_momentum / samples.front().angular_momentum;
  }
  double final_energy_ratio() const {
    return samples.back().kinetic_energy / samples.front().kinetic_energy;
  }
};

// One revolution per second (omega = 2 pi rad/s, 2.8 m/s at the wall), `revolutions` of them.
RotationRun run_rotation(const std::string& scheme, int resolution, double revolutions,
                         std::vector<std::string> overrides = {}) {
  const std::string res = std::to_string(resolution);
  overrides.push_back("method.transfer=" + scheme);
  overrides.push_back("domain.resolution=[" + res + "," + res + "]");
  Simulation sim(load_scene_config(
      std::string(TIDE_SOURCE_DIR) + "/tests/scenes/rotating_container.yaml", overrides));
  const double omega = 2.0 * std::numbers::pi;
  Particles& p = sim.state().particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 r = p.position[i] - kCentre;
    p.velocity[i] = omega * Vec2(-r.y(), r.x());
  }
  sim.state().cfl_speed = max_particle_velocity_component(p);
  RotationRun run{scheme, {}};
  auto sample = [&] {
    run.samples.push_back({sim.state().time, sim.measure().kinetic_energy,
                           particle_angular_momentum(sim.grid(), sim.state().particles,
                                                     sim.particle_mass(), kCentre)});
  };
  sample();
  const int frames = static_cast<int>(std::lround(revolutions * sim.config().time.fps));
  const int quarter = static_cast<int>(std::lround(0.25 * sim.config().time.fps));
  int noise_samples = 0;
  for (int f = 1; f <= frames; ++f) {
    sim.advance_frame();
    sample();
    if (f % quarter == 0) {
      run.mean_noise += testing::velocity_noise(sim.state().particles, sim.grid());
      ++noise_samples;
    }
  }
  if (noise_samples) run.mean_noise /= noise_samples;
  return run;
}

void write_csv(const std::vector<RotationRun>& runs, const std::string& path) {
  std::ofstream out(path);
  out << "scheme,time,kinetic_energy,angular_momentum\n";
  for (const RotationRun& r : runs)
    for (const Sample& s : r.samples)
      out << r.scheme << ',' << s.time << ',' << s.kinetic_energy << ',' << s.angular_momentum
          << '\n';
}

// The three runs are independent and run at the same time, on threads of their own (the results
// do not depend on how many threads a run gets), which keeps the wall time down.
std::vector<RotationRun> compare(int resolution, double revolutions) {
  const char* schemes[] = {"pic", "flip", "apic"};
  std::vector<RotationRun> runs(3);
  {
    std::vector<std::thread> workers;
    for (int i = 0; i < 3; ++i)
      workers.emplace_back([&, i] { runs[i] = run_rotation(schemes[i], resolution, revolutions); });
    for (std::thread& t : workers) t.join();
  }
  for (int i = 0; i < 3; ++i) {
    const char* scheme = schemes[i];
    const RotationRun& r = runs[i];
    std::printf("%d^2, %g revolutions, %s: angular momentum %.4f of the start, kinetic energy "
                "%.4f, velocity noise %.5f m/s\n",
                resolution, revolutions, scheme, r.final_ratio(), r.final_energy_ratio(),
                r.mean_noise);
    testing::record_number(std::string(scheme) + "_angular_momentum_ratio", r.final_ratio());
    testing::record_number(std::string(scheme) + "_kinetic_energy_ratio", r.final_energy_ratio());
  }
  return runs;
}

// CI size: 64 x 64, one revolution. Measured (2026-12-25): angular momentum PIC 0.6641, FLIP
// 0.9699, APIC 0.9669 of the start (kinetic energy 0.4469, 0.9418, 0.9359). (0.6683, 0.9737,
// 0.9716 on 2026-12-22, while the density correction packed particles into the wall's cut cells,
// outwards, which first raised the angular momentum by up to 1%.)
TEST(RotatingContainer, ApicKeepsItsAngularMomentumOverARevolutionAt64AndPicLosesIt) {
  const std::vector<RotationRun> runs = compare(64, 1);
  if (const char* path = std::getenv("TIDE_TRANSFER_STUDY_CSV")) write_csv(runs, path);
  const double pic = runs[0].final_ratio(), apic = runs[2].final_ratio();
  EXPECT_GE(apic, 0.95);
  EXPECT_LT(pic, 0.9);
  // The "APIC and FLIP within a few percent of the start": FLIP too. The exact flow is
  // steady, so no scheme may gain energy, and the two low-dissipation ones keep more than 90%
  // of it.
  EXPECT_GE(runs[1].final_ratio(), 0.95) << "FLIP";
  for (const RotationRun& r : runs) EXPECT_LE(r.final_energy_ratio(), 1.0);
  EXPECT_GE(runs[1].final_energy_ratio(), 0.9) << "FLIP";
  EXPECT_GE(runs[2].final_energy_ratio(), 0.9) << "APIC";
  EXPECT_LT(runs[0].final_energy_ratio(), runs[2].final_energy_ratio()) << "PIC dissipates most";
}

// Spurious velocity where the measure is unambiguous: the exact flow is affine, so what the
// block-affine fit of the velocity leaves (testing::velocity_noise) is all error. APIC's
// transfers add less of it than PIC's. The correction is switched off here because it moves
// particles with their velocity and C_p, which shifts an APIC particle's affine field by the
// displacement (README, "Resting pool and dam break"); before the fifth session's change to it
// that turned the order (PIC 0.00155, APIC 0.00174). Measured at 64^2 over one revolution
// (2026-12-25): without the correction PIC 0.00211, APIC 0.00130 m/s; with it (the test above)
// PIC 0.00205, APIC 0.00131, FLIP 0.00730.
TEST(RotatingContainer, WithoutTheDensityCorrectionApicHasLessSpuriousVelocityThanPic) {
  RotationRun pic, apic;
  {
    const std::vector<std::string> off = {"solver.density_correction.strength=0"};
    std::thread worker([&] { pic = run_rotation("pic", 64, 1, off); });
    apic = run_rotation("apic", 64, 1, off);
    worker.join();
  }
  std::printf("64^2, 1 revolution, no density correction: velocity noise PIC %.5f, APIC %.5f "
              "m/s\n", pic.mean_noise, apic.mean_noise);
  testing::record_number("pic_velocity_noise", pic.mean_noise);
  testing::record_number("apic_velocity_noise", apic.mean_noise);
  EXPECT_LT(apic.mean_noise, pic.mean_noise);
}

TEST(RotatingContainerSlow, ApicKeepsAngularMomentumOverFiveRevolutionsAt200AndPicLosesIt) {
  const std::vector<RotationRun> runs = compare(200, 5);
  if (const char* path = std::getenv("TIDE_TRANSFER_STUDY_CSV")) write_csv(runs, path);
  const double pic = runs[0].final_ratio(), apic = runs[2].final_ratio();
  EXPECT_GE(apic, 0.95);
  EXPECT_GT(apic, pic);
}

}  // namespace
}  // namespace tide
