# The seed's "Double Dam Breaking": two tall columns at both walls collapse and meet in the middle.
# 2 m x 2 m, 200 x 200 cells, 480 frames at 60 fps, density 1, inviscid (seed Table 1).
# Two 0.35 m x 0.8 m columns at 4 particles per cell: 22,400 particles (seed: 22,051).
domain:
  size: [2.0, 2.0]
  resolution: [200, 200]
  grid: mac
gravity: [0.0, -9.8]
fluid: {density: 1.0, viscosity: 0.0}
time: {fps: 60, frames: 480, cfl: 1.0}
solver:
  pressure: {linear_solver: mic0, tolerance: 1.0e-6, max_iterations: 1000}
particles: {per_cell: 4, seed: 1, seeding: jittered}
fluid_regions:
  - box: {min: [0.0, 0.0], max: [0.35, 0.8]}
  - box: {min: [1.65, 0.0], max: [2.0, 0.8]}
output: {dir: out/double_dam_break, every: 1, particle_format: vtp}
