# Martin & Moyce (1952) square column: a = 2.25 in = 0.05715 m of water in the corner of a
# 8a x 2a closed box, released at t = 0. T = t sqrt(g/a): one frame is 0.05 in T (fps =
# 20 / sqrt(a/g) = 262.0); 70 frames reach T = 3.5. Resolution 256 x 64 is 32 cells per a (the
# CI resolution). Reference data: tests/data/martin_moyce_1952_square.csv.
# Water's surface tension, 0.0728 N/m (20 C): the surge's tip is a few mm thick, near the
# capillary length sqrt(sigma / (rho g)) = 2.7 mm (README, Validation). Viscosity stays 0: the
# bulk Reynolds number is 4e4; the floor models (the laminar no-slip floor, the law of the wall)
# are the study's sweeps (apps/validation/martin_moyce.h), not the case.
domain:
  size: [0.4572, 0.1143]
  resolution: [256, 64]
  grid: mac
gravity: [0.0, -9.81]
fluid: {density: 1000.0, viscosity: 0.0, surface_tension: 0.0728}
time: {fps: 262.0, frames: 70, cfl: 1.0}
solver:
  pressure: {linear_solver: mic0, tolerance: 1.0e-6, max_iterations: 2000}
particles: {per_cell: 4, seed: 1, seeding: jittered}
fluid_regions:
  - box: {min: [0.0, 0.0], max: [0.05715, 0.05715]}
output: {dir: out/martin_moyce, every: 1, particle_format: none}
