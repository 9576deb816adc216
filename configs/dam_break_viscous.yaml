# The seed's viscous "Dam Breaking": the same column with viscosity 0.05 (seed Fig. 11).
# 2 m x 2 m, 200 x 200 cells, 480 frames at 60 fps, density 1, viscosity 0.05 (seed Table 1).
# 0.51 m column at 4 particles per cell: 10,404 particles (seed: 10,500).
domain:
  size: [2.0, 2.0]
  resolution: [200, 200]
  grid: mac
gravity: [0.0, -9.8]
fluid: {density: 1.0, viscosity: 0.05}
time: {fps: 60, frames: 480, cfl: 1.0}
solver:
  viscosity: {linear_solver: cg, tolerance: 1.0e-6, max_iterations: 1000}
  pressure: {linear_solver: mic0, tolerance: 1.0e-6, max_iterations: 1000}
particles: {per_cell: 4, seed: 1, seeding: jittered}
fluid_regions:
  - box: {min: [0.0, 0.0], max: [0.51, 0.51]}
output: {dir: out/dam_break_viscous, every: 1, particle_format: vtp}
