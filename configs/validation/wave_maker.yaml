# A piston wave maker against linear wave-maker theory (apps/validation/wave_maker.cpp): water
# h = 0.5 m deep in a 20 m tank, driven by a vertical piston whose face oscillates about x = 0.1 m
# as x = 0.1 - 0.02 cos(2 pi t / 1.2) m (a collider oscillation with phase -pi/2: it starts at
# rest at the back of its stroke, so the start is smooth in velocity). Linear theory gives the
# progressive wave's height over the stroke, H / S = 4 sinh^2(kh) / (sinh 2kh + 2kh) = 1.42 here
# (kh = 1.53, wavelength 2.05 m), so waves 0.057 m high (steepness H / L = 2.8%). Gauges 2, 3 and
# 4 depths from the piston read the surface by the fluid area in a 0.1 m strip, until anything
# reflected at the far wall could return (at the long-wave speed sqrt(g h): 17.1-17.5 s, hence
# the 20 m and the 525 frames). 1000 x 40 cells: 25 cells per depth.
domain:
  size: [20.0, 0.8]
  resolution: [1000, 40]
  grid: mac
gravity: [0.0, -9.81]
fluid: {density: 1000.0, viscosity: 0.0}
time: {fps: 30, frames: 525, cfl: 1.0}
solver:
  pressure: {linear_solver: mic0, tolerance: 1.0e-6, max_iterations: 1000}
particles: {per_cell: 4, seed: 1, seeding: jittered}
fluid_regions:
  - box: {min: [0.0, 0.0], max: [20.0, 0.5]}
colliders:
  - box: {min: [-0.5, 0.0], max: [0.1, 1.0]}
    oscillation: {amplitude: [0.02, 0.0], period: 1.2, phase: -1.5707963267948966}
output: {dir: out/validation_wave_maker, every: 1, particle_format: none}
