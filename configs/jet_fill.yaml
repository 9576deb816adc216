# A tank filled by a falling jet: a source near the top (0.06 m wide, 2 m/s downwards,
# 0.12 m^2/s) pours into an empty 1 m x 1 m tank, filling it to about 0.48 m, until the
# particle budget (20,000) stops the jet, at about 4.2 s, and says so once; the run is 5 s.
domain:
  size: [1.0, 1.0]
  resolution: [100, 100]
  grid: mac
gravity: [0.0, -9.8]
fluid: {density: 1000.0, viscosity: 0.0}
time: {fps: 60, frames: 300, cfl: 1.0}
solver:
  pressure: {linear_solver: mic0, tolerance: 1.0e-6, max_iterations: 1000}
particles: {per_cell: 4, seed: 1, seeding: jittered, max_count: 20000}
fluid_regions: []
sources:
  - box: {min: [0.27, 0.85], max: [0.33, 0.9]}
    velocity: [0.0, -2.0]
    rate: 0.12
output: {dir: out/jet_fill, every: 1, particle_format: vtp, render_range: 4.0}
