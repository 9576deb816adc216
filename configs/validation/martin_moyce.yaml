# Martin & Moyce (1952) square column: a = 2.25 in = 0.05715 m of water in the corner of a
# 8a x 2a closed box, released at t = 0. T = t sqrt(g/a): one frame is 0.05 in T (fps =
# 20 / sqrt(a/g) = 262.0); 70 frames reach T = 3.5. Resolution 256 x 64 is 32 cells per a (the
# CI resolution). Reference data: tests/data/martin_moyce_1952_square.csv.
# Water at 20 C on no-slip walls: viscosity 1.0e-3 Pa s, surface tension 0.0728 N/m. The bulk
# Reynolds number is 4e4, but the surge's tip is a few mm thick, near the capillary length
# sqrt(sigma / (rho g)) = 2.7 mm and a few times the floor's boundary layer (sqrt(nu t) = 0.48 mm
# at T = 3), so both act on the front (README, Validation). The no-slip walls are imposed by the
# viscosity stage's wall stress, on the walls themselves (solvers/viscosity.h). The study's sweeps
# run the inviscid free-slip scene (the case until the fifteenth session) and the floor's law of
# the wall beside it (apps/validation/martin_moyce.h).
domain:
  size: [0.4572, 0.1143]
  resolution: [256, 64]
  grid: mac
gravity: [0.0, -9.81]
fluid: {density: 1000.0, viscosity: 1.0e-3, surface_tension: 0.0728}
boundary: {left: {slip: no}, right: {slip: no}, bottom: {slip: no}, top: {slip: no}}
time: {fps: 262.0, frames: 70, cfl: 1.0}
solver:
  pressure: {linear_solver: mic0, tolerance: 1.0e-6, max_iterations: 2000}
particles: {per_cell: 4, seed: 1, seeding: jittered}
fluid_regions:
  - box: {min: [0.0, 0.0], max: [0.05715, 0.05715]}
output: {dir: out/martin_moyce, every: 1, particle_format: none}
