# A large dam break for parallel benchmarks (issue: both cores, used): the seed's dam break at
# 1024 x 1024 cells with a 1 m x 1 m column at 4 particles per cell: 1,048,576 particles.
# Run it for a few frames: `tide bench configs/large_dam_break.yaml --threads 1,2`.
domain:
  size: [2.0, 2.0]
  resolution: [1024, 1024]
  grid: mac
gravity: [0.0, -9.8]
fluid: {density: 1.0, viscosity: 0.0}
time: {fps: 60, frames: 10, cfl: 1.0}
solver:
  # mgpcg: its iteration count does not grow with the grid and its smoother runs on both
  # cores (MIC(0)'s triangular sweeps are sequential).
  pressure: {linear_solver: mgpcg, tolerance: 1.0e-6, max_iterations: 200}
particles: {per_cell: 4, seed: 1, seeding: jittered}
fluid_regions:
  - box: {min: [0.0, 0.0], max: [1.0, 1.0]}
output: {dir: out/large_dam_break, every: 1, particle_format: vtp}
