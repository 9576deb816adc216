# A resting pool: 0.25 m of water in a 1 m x 1 m closed box, 8 s. Any motion is spurious
# (apps/validation/resting_pool.cpp measures the largest particle speed and the kinetic energy
# over time, for lattice and jittered seeding). 100 x 100 cells. 8 s so that each quarter of
# the run (2 s) spans a period of the tank's sloshing mode (1.4 s): "not growing over the second
# half" compares the largest speeds of its two quarters, which over 2 s (quarters of 0.5 s) saw
# the phase of the slosh, not its envelope.
domain:
  size: [1.0, 1.0]
  resolution: [100, 100]
  grid: mac
gravity: [0.0, -9.81]
fluid: {density: 1000.0, viscosity: 0.0}
time: {fps: 60, frames: 480, cfl: 1.0}
solver:
  pressure: {linear_solver: mic0, tolerance: 1.0e-8, max_iterations: 2000}
particles: {per_cell: 4, seed: 1, seeding: jittered}
fluid_regions:
  - box: {min: [0.0, 0.0], max: [1.0, 0.25]}
output: {dir: out/resting_pool, every: 1, particle_format: none}
