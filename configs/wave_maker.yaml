# A wave maker in a long tank: a piston wall at the left end (a block from beyond the domain to
# x = 0.2 m) moves back and forth (x = 0.08 sin(2 pi t / 1.2) m, a collider oscillation) and
# sends waves down a 6 m tank of water 0.4 m deep, which run up a sloping beach at the far end.
domain:
  size: [6.0, 1.0]
  resolution: [240, 40]
  grid: mac
gravity: [0.0, -9.8]
fluid: {density: 1000.0, viscosity: 0.0}
time: {fps: 30, frames: 240, cfl: 1.0}
solver:
  pressure: {linear_solver: mic0, tolerance: 1.0e-6, max_iterations: 1000}
particles: {per_cell: 4, seed: 1, seeding: jittered}
fluid_regions:
  - box: {min: [0.0, 0.0], max: [6.0, 0.4]}
colliders:
  - box: {min: [-0.5, 0.0], max: [0.2, 1.2]}
    oscillation: {amplitude: [0.08, 0.0], period: 1.2}
  - polygon: {vertices: [[4.2, 0.0], [6.0, 0.0], [6.0, 0.7]]}
output: {dir: out/wave_maker, every: 1, particle_format: vtp, render_range: 1.0}
