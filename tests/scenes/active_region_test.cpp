// Work in proportion to the liquid (grids/active_region.h, solvers/active_fields.h): a run whose
// stages work on the region near the liquid gives, frame by frame, the bits of the same run over
// the whole grid (StepParams::whole_grid), in every particle and in the fields a checkpoint
// keeps; and outside the region the fields hold their background values. The scenes reach every
// path that writes a field: FLIP and APIC, advection-reflection, CFL 5 (particles moving several
// cells a substep, seven extrapolation layers), two bodies in one row and in separate rows,
// viscosity, the law of the wall, surface tension on no-slip walls, static, moving and rotating
// colliders, sources and drains, the narrowest region (one extrapolation layer) beside
// colliders with the widest surface radius, no density correction, the parallel binning
// (65,536 particles or more), and parameters changed in mid-run (the level set's far value
// with the surface's radius).

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "scenes/scene_test_util.h"
#include "solvers/liquid_level_set.h"

namespace tide {
namespace {

struct RegionCase {
  const char* name;
  const char* scene;
  std::vector<std::string> overrides;
  int frames;
  bool change_radius = false;  // solver.surface.radius 2 from frame 5 on (set_parameters)
};

std::vector<RegionCase> region_cases() {
  return {
      {"dam_break_cfl5", "dam_break", {"time.cfl=5"}, 60},
      {"dam_break_apic", "dam_break", {"method.transfer=apic"}, 30},
      {"dam_break_reflection", "dam_break", {"method.advection_reflection=true"}, 30},
      {"water_drop", "water_drop", {}, 40},
      {"double_dam_break", "double_dam_break", {}, 30},
      {"viscous_wall_law", "dam_break_viscous", {"boundary.bottom.slip=wall_law"}, 20},
      {"martin_moyce", "validation/martin_moyce", {}, 20},
      {"channel_cylinder", "channel_cylinder", {}, 20},
      {"paddle_tank", "paddle_tank", {}, 30},
      {"water_wheel", "water_wheel", {}, 40},
      {"jet_fill", "jet_fill", {}, 30},
      {"paddle_tank_narrow", "paddle_tank",
       {"solver.extrapolation.layers=1", "solver.surface.radius=2"}, 30},
      {"dam_break_no_density_correction", "dam_break",
       {"solver.density_correction.strength=0"}, 20},
      {"dam_break_83k_particles", "dam_break",
       {"domain.resolution=[400,400]", "particles.per_cell=9"}, 4},
      {"dam_break_radius_changed", "dam_break", {}, 12, true},
  };
}

// Faces outside the region hold 0, but for those the boundary stages wrote (a moving solid's).
void expect_background_outside_the_region(const Simulation& sim, const std::string& where) {
  const SimState& s = sim.state();
  const Grid& grid = sim.grid();
  ASSERT_TRUE(s.velocity_region.has_value()) << where;
  ASSERT_TRUE(s.scratch_region.has_value()) << where;
  std::vector<std::uint8_t> in_velocity(static_cast<std::size_t>(grid.num_faces()), 0);
  for (FaceId f : s.velocity_region->faces) in_velocity[f] = 1;
  const std::vector<std::uint8_t> in_velocity_region = in_velocity;
  for (FaceId f : s.solid_faces_written) in_velocity[f] = 1;
  const bool saved = s.face_velocity_saved.size() == grid.num_faces();
  std::size_t bad_velocity = 0, bad_weight = 0, bad_saved = 0;
  for (FaceId f = 0; f < grid.num_faces(); ++f) {
    bad_saved += saved && !in_velocity_region[f] && s.face_velocity_saved[f] != 0.0;
    if (in_velocity[f]) continue;
    bad_velocity += s.face_velocity[f] != 0.0;
    bad_weight += s.face_weight[f] != 0.0;
  }
  EXPECT_EQ(bad_velocity, 0u) << where;
  EXPECT_EQ(bad_weight, 0u) << where;
  EXPECT_EQ(bad_saved, 0u) << where;
  std::vector<std::uint8_t> in_scratch(static_cast<std::size_t>(grid.num_cells()), 0);
  for (CellId c : s.scratch_region->cells) in_scratch[c] = 1;
  const double far = liquid_phi_far(grid, sim.config().step.surface);
  std::size_t bad_phi = 0;
  for (CellId c = 0; c < grid.num_cells(); ++c) bad_phi += !in_scratch[c] && s.liquid_phi[c] != far;
  EXPECT_EQ(bad_phi, 0u) << where;
  std::vector<std::uint8_t> in_scratch_faces(static_cast<std::size_t>(grid.num_faces()), 0);
  for (FaceId f : s.scratch_region->faces) in_scratch_faces[f] = 1;
  std::size_t bad_valid = 0;
  for (FaceId f = 0; f < grid.num_faces(); ++f)
    bad_valid += !in_scratch_faces[f] && s.face_valid[f];
  EXPECT_EQ(bad_valid, 0u) << where;
  // The pressure is 0 but in the last solve's cells.
  ASSERT_TRUE(s.pressure_cells.has_value()) << where;
  std::vector<std::uint8_t> solved(static_cast<std::size_t>(grid.num_cells()), 0);
  for (CellId c : *s.pressure_cells) solved[c] = 1;
  std::size_t bad_pressure = 0;
  for (CellId c = 0; c < grid.num_cells(); ++c)
    bad_pressure += !solved[c] && s.cell_pressure[c] != 0.0;
  EXPECT_EQ(bad_pressure, 0u) << where;
  // The density correction's scratch is back to its background after every call.
  EXPECT_TRUE((s.cell_density.array() == 0.0).all()) << where;
  EXPECT_TRUE((s.face_displacement.array() == 0.0).all()) << where;
  EXPECT_TRUE(std::all_of(s.cell_void.begin(), s.cell_void.end(), [](auto v) { return v == 1; }))
      << where;
}

TEST(ActiveRegionScenes, RunsOnTheRegionGiveTheBitsOfRunsOverTheWholeGrid) {
  for (const RegionCase& c : region_cases()) {
    SceneConfig config = testing::bundled_scene(c.scene, c.overrides);
    Simulation region_run(config);
    config.step.whole_grid = true;
    Simulation whole_run(config);
    // The region is what a substep works on: smaller than the grid on every scene here.
    std::size_t largest_region = 0;
    for (int f = 1; f <= c.frames; ++f) {
      if (c.change_radius && f == 5)
        for (Simulation* sim : {&region_run, &whole_run}) {
          StepParams step = sim->config().step;
          step.surface.radius = 2.0;
          sim->set_parameters(step, sim->config().time);
        }
      region_run.advance_frame();
      whole_run.advance_frame();
      const std::string where = std::string(c.name) + ", frame " + std::to_string(f);
      const SimState& a = region_run.state();
      const SimState& b = whole_run.state();
      ASSERT_EQ(a.particles.size(), b.particles.size()) << where;
      ASSERT_TRUE(a.particles.position == b.particles.position) << where;
      ASSERT_TRUE(a.particles.velocity == b.particles.velocity) << where;
      ASSERT_TRUE(a.particles.affine == b.particles.affine) << where;
      ASSERT_TRUE(a.face_velocity == b.face_velocity) << where;
      ASSERT_TRUE(a.liquid_phi == b.liquid_phi) << where;
      ASSERT_TRUE(a.cell_pressure == b.cell_pressure) << where;
      ASSERT_TRUE(a.face_weight == b.face_weight) << where;
      ASSERT_TRUE(a.face_velocity_saved == b.face_velocity_saved) << where;
      ASSERT_TRUE(a.face_valid == b.face_valid) << where;
      ASSERT_EQ(a.cfl_speed, b.cfl_speed) << where;
      EXPECT_FALSE(b.velocity_region.has_value()) << where;
      expect_background_outside_the_region(region_run, where);
      if (HasFatalFailure()) return;
      largest_region = std::max(largest_region, a.velocity_region->cells.size());
    }
    EXPECT_LT(largest_region, static_cast<std::size_t>(region_run.grid().num_cells())) << c.name;
    std::printf("%s: %d frames, largest region %zu of %d cells\n", c.name, c.frames,
                largest_region, region_run.grid().num_cells());
  }
}

}  // namespace
}  // namespace tide
