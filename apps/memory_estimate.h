#pragma once
// What a scene will need in memory at the start, so that a scene that cannot fit is refused
// with a message (exit 2) instead of ending in the kernel's out-of-memory killer (or
// std::bad_alloc) after its seeding has filled the machine.
//
// The figures per cell and per particle were measured (peak resident set of `tide run`, one
// frame, Release build, 2026-12-24): 1024^2 and 2048^2 cells with a quarter of them liquid, 1 to
// 16 particles per cell, FLIP and APIC. The grid, the pressure system and the solver's levels
// take about 500 bytes a cell, a particle 60 bytes (90 with APIC's affine matrix); the estimate
// came within 5% of each measured peak (2.16 against 2.10 GB at 2048^2). It is an estimate of
// the start: sources that emit later, and a splash that spreads the liquid, are not counted.

#include <string>

namespace tide {

struct SceneConfig;

struct MemoryEstimate {
  double cells = 0.0;      // grid cells
  double particles = 0.0;  // particles the fluid regions seed, estimated from their area
  double bytes = 0.0;
};

inline constexpr double kBytesPerCell = 500.0;
inline constexpr double kBytesPerParticle = 60.0;
inline constexpr double kBytesPerApicParticle = 90.0;

// kBytesPerApicParticle with APIC's affine matrices, kBytesPerParticle otherwise.
double bytes_per_particle(const SceneConfig& config);

// The regions' area is measured on a lattice of at most 512 x 512 points over the domain
// (points inside a fluid region and outside every collider at t = 0). With `cheap_bound`, a
// domain full of liquid stands in for that measurement (an upper bound, no shape is tested).
MemoryEstimate estimate_memory(const SceneConfig& config, bool cheap_bound = false);

// Total physical memory of this machine in bytes (sysconf), or the container's memory limit
// (cgroup) where that is lower; 0 if unknown.
double physical_memory_bytes();

// Three significant digits in binary units: "23.5 GiB", "580 MiB", "512 B".
std::string format_bytes(double bytes);

}  // namespace tide
