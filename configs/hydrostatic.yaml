# A resting pool: 0.5 m of water at rest in a 2 m x 2 m closed box, 4 s. The fluid must stay at
# rest: any motion is spurious (discretisation error at the free surface and walls).
domain:
  size: [2.0, 2.0]
  resolution: [200, 200]
  grid: mac
gravity: [0.0, -9.8]
fluid: {density: 1000.0, viscosity: 0.0}
time: {fps: 60, frames: 240, cfl: 1.0}
solver:
  pressure: {linear_solver: mic0, tolerance: 1.0e-8, max_iterations: 2000}
particles: {per_cell: 4, seed: 1, seeding: jittered}
fluid_regions:
  - box: {min: [0.0, 0.0], max: [2.0, 0.5]}
output: {dir: out/hydrostatic, every: 10, particle_format: vtp}
