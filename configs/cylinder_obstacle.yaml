# A dam break against a circular obstacle: a 0.6 m x 1.2 m column collapses and its surge hits
# a fixed cylinder (radius 0.15 m) resting near the floor, splitting over and around it.
# The cylinder is a collider: fractional solid weights in the pressure solve (Batty et al. 2007).
domain:
  size: [2.0, 2.0]
  resolution: [200, 200]
  grid: mac
gravity: [0.0, -9.8]
fluid: {density: 1000.0, viscosity: 0.0}
time: {fps: 60, frames: 240, cfl: 1.0}
solver:
  pressure: {linear_solver: mic0, tolerance: 1.0e-6, max_iterations: 1000}
particles: {per_cell: 4, seed: 1, seeding: jittered}
fluid_regions:
  - box: {min: [0.0, 0.0], max: [0.6, 1.2]}
colliders:
  - circle: {center: [1.2, 0.3], radius: 0.15}
output: {dir: out/cylinder_obstacle, every: 1, particle_format: vtp}
