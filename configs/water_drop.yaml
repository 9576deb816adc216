# The seed's "Water Drop": a disc of water falls into a resting layer.
# 2 m x 2 m, 200 x 200 cells, 480 frames at 60 fps, density 1, inviscid (seed Table 1).
# A 0.25 m deep layer and a disc of radius 0.2 m at 4 particles per cell: 25,024 particles
# (seed: 25,073).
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
  - box: {min: [0.0, 0.0], max: [2.0, 0.25]}
  - circle: {center: [1.0, 1.2], radius: 0.2}
output: {dir: out/water_drop, every: 1, particle_format: vtp}
