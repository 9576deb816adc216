// Particle <-> grid transfers on the MAC grid: face-stencil interpolation, P2G (particles_to_faces),
// G2P (faces_to_particles, PIC/FLIP blend) and the particle bins they walk.
//
// Every test checks a known answer: an analytic field, a conservation law, a brute-force
// recomputation, or bitwise equality where the arithmetic is the same.

#include <gtest/gtest.h>

#include "transfer/sample_on_faces.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <utility>
#include <vector>

#include "core/parallel.h"
#include "core/particle_seeding.h"
#include "grids/mac_grid.h"
#include "transfer/faces_to_particles.h"
#include "transfer/particle_bins.h"
#include "transfer/particles_to_faces.h"
#include "solvers/solver_test_util.h"

namespace tide {
namespace {

const Box2 kUnit{Vec2(0.0, 0.0), Vec2(1.0, 1.0)};

Particles seed(const MacGrid& grid, const Shape& region, SeedingPattern pattern,
               const Vec2& velocity = Vec2::Zero(), std::uint64_t seed = 1) {
  Particles p;
  seed_particles(grid.domain(), grid.spacing(), {{region, velocity}}, {},
                 {.per_cell = 4, .pattern = pattern, .seed = seed}, p);
  return p;
}

// An arbitrary affine vector field (non-zero gradient in every entry).
Vec2 linear_velocity(const Vec2& x) {
  return Vec2(0.3 + 2.0 * x.x() - 1.5 * x.y(), -0.2 + 0.5 * x.x() + 3.0 * x.y());
}

using tide::testing::sample_on_faces;

// Velocities up to 3 m/s on every face.
FaceField random_face_field(const Grid& grid, std::uint32_t seed) {
  return testing::random_face_field(grid, seed, 3.0);
}

void randomize_velocities(Particles& p, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> v(-2.0, 2.0);
  for (Vec2& vel : p.velocity) vel = Vec2(v(rng), v(rng));
}


bool bitwise_equal(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

struct Transfer {
  ParticleBins bins;
  FaceField u;
  FaceField weight;
};

Transfer p2g(const MacGrid& grid, const Particles& p) {
  Transfer t;
  bin_particles(grid, p, t.bins);
  particles_to_faces(grid, p, t.bins, t.u, t.weight);
  return t;
}

// ---------------------------------------------------------------------------------------------
// Interpolation

TEST(InterpolateVelocity, ReproducesAffineAndBilinearFieldsAtRandomInteriorPoints) {
  // Both a square unit grid and a rectangular, offset one with non-square cells. Inside the
  // sample hull of both components (half a cell from the walls) bilinear interpolation of a
  // face field sampled from an affine field is exact: tolerance 1e-12 (round-off only). So is
  // an x y term, but only for bilinear (tensor-product tent) weights on the lattice of the
  // component's own faces: a partition of unity that reproduces affine fields but mixes other
  // faces, or weights taken on the wrong lattice, misses it. Four faces per component inside.
  auto bilinear = [](const Vec2& x) {
    return Vec2(0.3 + 2.0 * x.x() - 1.5 * x.y() + 4.0 * x.x() * x.y(),
                -0.2 + 0.5 * x.x() + 3.0 * x.y() - 2.5 * x.x() * x.y());
  };
  const MacGrid grids[] = {MacGrid(kUnit, 32, 32),
                           MacGrid(Box2{Vec2(-0.5, 0.25), Vec2(1.5, 1.25)}, 40, 24)};
  for (const MacGrid& grid : grids) {
    const FaceField u = sample_on_faces(grid, linear_velocity);
    const FaceField ub = sample_on_faces(grid, bilinear);
    const Box2 b = grid.domain();
    const Vec2 inset = 0.5 * grid.spacing() + Vec2::Constant(1e-9);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> ux(b.min.x() + inset.x(), b.max.x() - inset.x());
    std::uniform_real_distribution<double> uy(b.min.y() + inset.y(), b.max.y() - inset.y());
    for (int k = 0; k < 2000; ++k) {
      const Vec2 x(ux(rng), uy(rng));
      for (const auto& [field, want] : {std::pair{&u, linear_velocity(x)}, std::pair{&ub, bilinear(x)}}) {
        const Vec2 got = interpolate_velocity(grid, *field, x);
        EXPECT_NEAR(got.x(), want.x(), 1e-12) << x.transpose();
        EXPECT_NEAR(got.y(), want.y(), 1e-12) << x.transpose();
      }
      for (int a = 0; a < 2; ++a)
        EXPECT_EQ(grid.face_stencil(static_cast<Axis>(a), x).count, 4) << x.transpose();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// P2G then G2P

TEST(ParticlesToFaces, PicRoundTripOfAUniformVelocityReturnsItForEveryParticle) {
  // Partly filled domain (a pool plus a drop): faces at the fluid's edge have partial support.
  // Every face a particle reads has received that particle's own weight, so it holds the
  // weighted mean of identical values: the round trip is exact up to round-off (1e-12).
  const MacGrid grid(kUnit, 32, 32);
  const Vec2 v0(0.7, -1.3);
  const Shape fluid = Shape::union_of({Shape::box(Vec2(0.0, 0.0), Vec2(1.0, 0.3)),
                                       Shape::circle(Vec2(0.45, 0.65), 0.2)});
  Particles p = seed(grid, fluid, SeedingPattern::kJittered, v0, 3);
  ASSERT_GT(p.size(), 1500u);
  const Transfer t = p2g(grid, p);
  for (FaceId f = 0; f < grid.num_faces(); ++f) {
    if (t.weight[f] > 0.0)
      EXPECT_NEAR(t.u[f], v0[axis_index(grid.face_axis(f))], 1e-12) << f;
    else
      EXPECT_EQ(t.u[f], 0.0) << f;  // documented: zero-weight faces get 0
  }
  for (Vec2& v : p.velocity) v = Vec2(99.0, 99.0);  // PIC must not read the old velocity
  faces_to_particles(grid, t.u, t.u, 0.0, p);
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_NEAR(p.velocity[k].x(), v0.x(), 1e-12) << k;
    EXPECT_NEAR(p.velocity[k].y(), v0.y(), 1e-12) << k;
  }
}

TEST(ParticlesToFaces, PicRoundTripOfALinearVelocityIsExactInTheFullyCoveredInterior) {
  // Fluid fills the whole domain with the regular 2 x 2 lattice per cell. The tent-weighted
  // mean of an affine field over a face's support equals the field at the face centre exactly
  // when the particles in the support are placed symmetrically about the face (their weighted
  // centroid is the face centre) - true for the lattice, not for jittered particles (the P2G
  // average is then only first-order accurate, by design of the PIC kernel). Particles at least
  // 2 cells from the walls read only faces whose support is entirely inside the fluid.
  const MacGrid grid(kUnit, 32, 32);
  Particles p = seed(grid, Shape::box(Vec2(0, 0), Vec2(1, 1)), SeedingPattern::kLattice);
  ASSERT_EQ(p.size(), 4u * 32u * 32u);
  for (std::size_t k = 0; k < p.size(); ++k) p.velocity[k] = linear_velocity(p.position[k]);
  const Transfer t = p2g(grid, p);
  faces_to_particles(grid, t.u, t.u, 0.0, p);
  const double h = grid.min_cell_size();
  int checked = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec2& x = p.position[k];
    if (x.minCoeff() < 2.0 * h || x.maxCoeff() > 1.0 - 2.0 * h) continue;
    for (int a = 0; a < 2; ++a) {
      const Stencil s = grid.face_stencil(static_cast<Axis>(a), x);
      for (int m = 0; m < s.count; ++m) ASSERT_GT(t.weight[s.id[m]], 0.0);
    }
    const Vec2 want = linear_velocity(x);
    EXPECT_NEAR(p.velocity[k].x(), want.x(), 1e-12) << x.transpose();
    EXPECT_NEAR(p.velocity[k].y(), want.y(), 1e-12) << x.transpose();
    ++checked;
  }
  EXPECT_EQ(checked, 4 * 28 * 28);
}

TEST(FacesToParticles, FlipWithNoGridChangeLeavesParticleVelocitiesBitwiseUnchanged) {
  // flip_ratio 1, u_new == u_old: v <- 0 * v_pic + (v + I(0)) = v exactly.
  const MacGrid grid(kUnit, 32, 32);
  Particles p = seed(grid, Shape::box(Vec2(0.1, 0.0), Vec2(0.9, 0.6)), SeedingPattern::kJittered);
  randomize_velocities(p, 5);
  const std::vector<Vec2> before = p.velocity;
  const FaceField u = random_face_field(grid, 6);
  faces_to_particles(grid, u, u, 1.0, p);
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_EQ(p.velocity[k].x(), before[k].x()) << k;
    EXPECT_EQ(p.velocity[k].y(), before[k].y()) << k;
  }
}

TEST(FacesToParticles, FlipRatioZeroIsBitwiseThePicInterpolation) {
  const MacGrid grid(kUnit, 32, 32);
  Particles p = seed(grid, Shape::box(Vec2(0.0, 0.0), Vec2(1.0, 0.7)), SeedingPattern::kJittered);
  randomize_velocities(p, 7);
  const FaceField u_new = random_face_field(grid, 8);
  const FaceField u_old = random_face_field(grid, 9);
  faces_to_particles(grid, u_new, u_old, 0.0, p);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec2 pic = interpolate_velocity(grid, u_new, p.position[k]);
    EXPECT_EQ(p.velocity[k].x(), pic.x()) << k;
    EXPECT_EQ(p.velocity[k].y(), pic.y()) << k;
  }
}

TEST(FacesToParticles, BlendIsTheConvexCombinationOfPicAndFlip) {
  // v(0.3) = 0.7 * v_pic + 0.3 * v_flip with v_pic = I(u_new), v_flip = v + I(u_new - u_old),
  // both computed independently here; tolerance 1e-13 (values are O(10)).
  const MacGrid grid(kUnit, 32, 32);
  Particles p = seed(grid, Shape::circle(Vec2(0.5, 0.5), 0.35), SeedingPattern::kJittered);
  randomize_velocities(p, 10);
  const FaceField u_new = random_face_field(grid, 11);
  const FaceField u_old = random_face_field(grid, 12);
  const FaceField delta = u_new - u_old;
  Particles pic = p, flip = p, blend = p;
  faces_to_particles(grid, u_new, u_old, 0.0, pic);
  faces_to_particles(grid, u_new, u_old, 1.0, flip);
  faces_to_particles(grid, u_new, u_old, 0.3, blend);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec2 v_pic = interpolate_velocity(grid, u_new, p.position[k]);
    const Vec2 v_flip = p.velocity[k] + interpolate_velocity(grid, delta, p.position[k]);
    for (int a = 0; a < 2; ++a) {
      EXPECT_NEAR(flip.velocity[k][a], v_flip[a], 1e-13) << k;
      EXPECT_NEAR(blend.velocity[k][a], 0.7 * v_pic[a] + 0.3 * v_flip[a], 1e-13) << k;
      EXPECT_NEAR(blend.velocity[k][a], 0.7 * pic.velocity[k][a] + 0.3 * flip.velocity[k][a],
                  1e-13)
          << k;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Conservation and determinism of P2G

TEST(ParticlesToFaces, ConservesMomentumPerAxis) {
  // Each particle's kernel weights over the faces of one axis sum to 1, so
  //   sum_f w_f = N   and   sum_f w_f u_f = sum_p v_p[axis]
  // for any particle velocities (uniform and random), to 1e-10.
  const MacGrid grid(kUnit, 32, 32);
  const Shape fluid = Shape::union_of({Shape::box(Vec2(0.0, 0.0), Vec2(0.6, 0.5)),
                                       Shape::circle(Vec2(0.7, 0.75), 0.18)});
  for (int variant = 0; variant < 2; ++variant) {
    SCOPED_TRACE(variant == 0 ? "uniform" : "random");
    Particles p = seed(grid, fluid, SeedingPattern::kJittered, Vec2(0.8, -0.45), 21);
    if (variant == 1) randomize_velocities(p, 22);
    const Transfer t = p2g(grid, p);
    double weight[2] = {0.0, 0.0}, momentum[2] = {0.0, 0.0}, expected[2] = {0.0, 0.0};
    for (FaceId f = 0; f < grid.num_faces(); ++f) {
      const int a = axis_index(grid.face_axis(f));
      weight[a] += t.weight[f];
      momentum[a] += t.weight[f] * t.u[f];
    }
    for (const Vec2& v : p.velocity) {
      expected[0] += v.x();
      expected[1] += v.y();
    }
    for (int a = 0; a < 2; ++a) {
      EXPECT_NEAR(weight[a], static_cast<double>(p.size()), 1e-10);
      EXPECT_NEAR(momentum[a], expected[a], 1e-10);
    }
    if (variant == 0) {
      EXPECT_NEAR(momentum[0], 0.8 * static_cast<double>(p.size()), 1e-10);
      EXPECT_NEAR(momentum[1], -0.45 * static_cast<double>(p.size()), 1e-10);
    }
  }
}

TEST(ParticlesToFaces, ResultIsBitwiseIdenticalWithOneAndTwoThreads) {
  // 256 x 256 cells, ~200k jittered particles with random velocities: the striped scatter must
  // give the same bits whatever the thread count.
  const MacGrid grid(kUnit, 256, 256);
  Particles p = seed(grid, Shape::box(Vec2(0.0, 0.0), Vec2(1.0, 0.78)), SeedingPattern::kJittered);
  ASSERT_GT(p.size(), 190000u);
  randomize_velocities(p, 31);
  // Shuffle so the bin order differs from the seeding order.
  std::mt19937 rng(32);
  std::vector<std::size_t> perm(p.size());
  for (std::size_t k = 0; k < perm.size(); ++k) perm[k] = k;
  std::shuffle(perm.begin(), perm.end(), rng);
  Particles shuffled;
  for (std::size_t k : perm) shuffled.push_back(p.position[k], p.velocity[k]);

  Transfer one, two;
  {
    ThreadLimit limit(1);
    one = p2g(grid, shuffled);
  }
  {
    ThreadLimit limit(2);
    two = p2g(grid, shuffled);
  }
  EXPECT_TRUE(bitwise_equal(one.u, two.u));
  EXPECT_TRUE(bitwise_equal(one.weight, two.weight));
  EXPECT_EQ(one.bins.order, two.bins.order);
  // And the result is a real transfer: total weight per axis = N.
  const double wx = one.weight.head(grid.num_x_faces()).sum();
  const double wy = one.weight.tail(grid.num_faces() - grid.num_x_faces()).sum();
  EXPECT_NEAR(wx, static_cast<double>(p.size()), 1e-8);
  EXPECT_NEAR(wy, static_cast<double>(p.size()), 1e-8);
}

// ---------------------------------------------------------------------------------------------
// Bins

TEST(BinParticles, ListsEveryParticleOnceInItsOwnCellInIncreasingIndexOrder) {
  // 32 x 32 on [0,1]^2 (h = 1/32 exactly, so floor(x * 32) is the exact cell column). The
  // particles are shuffled, include points exactly on cell edges, on the domain boundary and
  // outside the domain (clamped to the nearest cell).
  const MacGrid grid(kUnit, 32, 32);
  Particles p = seed(grid, Shape::box(Vec2(0.2, 0.0), Vec2(0.8, 0.5)), SeedingPattern::kJittered);
  const double h = 1.0 / 32.0;
  p.push_back(Vec2(4 * h, 7 * h), Vec2::Zero());        // a node
  p.push_back(Vec2(0.0, 0.0), Vec2::Zero());            // domain corner
  p.push_back(Vec2(1.0, 1.0), Vec2::Zero());            // far corner (clamped to the last cell)
  p.push_back(Vec2(-0.3, 0.5), Vec2::Zero());           // outside, left
  p.push_back(Vec2(0.5, 1.7), Vec2::Zero());            // outside, above
  p.push_back(Vec2(9 * h, 0.95), Vec2::Zero());         // on a vertical edge
  std::mt19937 rng(41);
  std::vector<std::size_t> perm(p.size());
  for (std::size_t k = 0; k < perm.size(); ++k) perm[k] = k;
  std::shuffle(perm.begin(), perm.end(), rng);
  Particles q;
  for (std::size_t k : perm) q.push_back(p.position[k], p.velocity[k]);

  ParticleBins bins;
  bin_particles(grid, q, bins);
  const Index n = static_cast<Index>(q.size());
  const Index cells = grid.num_cells();

  // The cell of each particle, from first principles (clamped floor of x / h).
  auto expected_cell = [&](const Vec2& x) {
    const Index i = std::clamp<Index>(static_cast<Index>(std::floor(x.x() * 32.0)), 0, 31);
    const Index j = std::clamp<Index>(static_cast<Index>(std::floor(x.y() * 32.0)), 0, 31);
    return grid.cell(i, j);
  };
  ASSERT_EQ(bins.particle_cell.size(), q.size());
  for (Index k = 0; k < n; ++k) EXPECT_EQ(bins.particle_cell[k], expected_cell(q.position[k])) << k;

  ASSERT_EQ(static_cast<Index>(bins.cell_start.size()), cells + 1);
  EXPECT_EQ(bins.cell_start.front(), 0);
  EXPECT_EQ(bins.cell_start.back(), n);
  ASSERT_EQ(static_cast<Index>(bins.order.size()), n);
  std::vector<int> seen(q.size(), 0);
  std::vector<CellId> occupied;
  for (CellId c = 0; c < cells; ++c) {
    ASSERT_LE(bins.cell_start[c], bins.cell_start[c + 1]);
    const auto list = bins.particles_in(c);
    if (!list.empty()) occupied.push_back(c);
    for (std::size_t m = 0; m < list.size(); ++m) {
      const Index k = list[m];
      ASSERT_GE(k, 0);
      ASSERT_LT(k, n);
      ++seen[k];
      EXPECT_EQ(expected_cell(q.position[k]), c) << k;
      if (m > 0) { EXPECT_LT(list[m - 1], k); }
    }
  }
  for (Index k = 0; k < n; ++k) EXPECT_EQ(seen[k], 1) << k;
  EXPECT_EQ(bins.occupied, occupied);
  // Cell counts agree with a direct count.
  std::vector<Index> count(cells, 0);
  for (Index k = 0; k < n; ++k) ++count[expected_cell(q.position[k])];
  for (CellId c = 0; c < cells; ++c)
    EXPECT_EQ(bins.cell_start[c + 1] - bins.cell_start[c], count[c]) << c;
}

TEST(BinParticles, LargeParticleSetsBinLikeAStableSortAtAnyThreadCount) {
  // 200,000 particles (above the size where binning goes parallel) in random order on a
  // 128 x 128 grid: the bins must equal a stable sort of the indices by cell, at 1 and 2 threads.
  const MacGrid grid(kUnit, 128, 128);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.05, 1.05);  // some outside: clamped into edge cells
  Particles q;
  for (int k = 0; k < 200000; ++k) q.push_back(Vec2(u(rng), u(rng)), Vec2::Zero());
  std::vector<CellId> cell(q.size());
  for (std::size_t k = 0; k < q.size(); ++k) cell[k] = grid.locate(q.position[k]);
  std::vector<Index> want(q.size());
  for (std::size_t k = 0; k < want.size(); ++k) want[k] = static_cast<Index>(k);
  std::stable_sort(want.begin(), want.end(), [&](Index a, Index b) { return cell[a] < cell[b]; });
  for (int threads : {1, 2}) {
    ThreadLimit limit(threads);
    ParticleBins bins;
    bin_particles(grid, q, bins);
    EXPECT_EQ(bins.order, want) << threads << " threads";
    EXPECT_EQ(bins.particle_cell, cell);
    for (std::size_t k = 0; k < want.size(); ++k) {
      const CellId c = cell[want[k]];
      ASSERT_LE(bins.cell_start[c], static_cast<Index>(k));
      ASSERT_GT(bins.cell_start[c + 1], static_cast<Index>(k));
    }
    std::vector<CellId> occupied(cell.begin(), cell.end());
    std::sort(occupied.begin(), occupied.end());
    occupied.erase(std::unique(occupied.begin(), occupied.end()), occupied.end());
    EXPECT_EQ(bins.occupied, occupied);
  }
}

// The stripe walk visits the occupied cells only, but in the order of the full walk it
// replaced: even stripes, then odd ones; inside a stripe row by row, left to right, each cell's
// particles in bin order. The reference walks every cell of every stripe.
TEST(ColumnStripes, VisitEveryParticleOnceInTheFixedStripeRowCellOrder) {
  std::mt19937 rng(3);
  for (const auto& [nx, ny] : {std::pair<Index, Index>{200, 9}, {70, 23}, {3, 5}}) {
    const MacGrid grid(Box2(Vec2(0.0, 0.0), Vec2(1.0, 0.5)), nx, ny);
    std::uniform_real_distribution<double> ux(0.0, 1.0), uy(0.0, 0.5);
    Particles q;
    // Clustered and sparse: half the particles in the left fifth and none in the middle half
    // of the height, so many cells and whole rows stay empty.
    for (int k = 0; k < 3000; ++k) {
      const double y = 0.25 * uy(rng);
      q.push_back(Vec2(k % 2 ? ux(rng) : 0.2 * ux(rng), k % 3 ? y : 0.5 - y), Vec2::Zero());
    }
    ParticleBins bins;
    bin_particles(grid, q, bins);
    const Index width = std::max<Index>(2, nx / 32);
    const Index stripes = (nx + width - 1) / width;
    std::vector<Index> want;
    for (Index parity = 0; parity < 2; ++parity)
      for (Index stripe = parity; stripe < stripes; stripe += 2)
        for (Index j = 0; j < ny; ++j)
          for (Index i = stripe * width; i < std::min(nx, (stripe + 1) * width); ++i)
            for (Index p : bins.particles_in(grid.cell(i, j))) want.push_back(p);
    ASSERT_EQ(want.size(), q.size());
    {
      ThreadLimit limit(1);
      std::vector<Index> got;
      for_each_particle_in_column_stripes(grid, bins, [&](Index p) { got.push_back(p); });
      EXPECT_EQ(got, want) << nx << " x " << ny;
    }
    ThreadLimit limit(2);
    std::vector<std::atomic<int>> visits(q.size());
    for_each_particle_in_column_stripes(grid, bins, [&](Index p) { visits[p].fetch_add(1); });
    for (std::size_t k = 0; k < q.size(); ++k) ASSERT_EQ(visits[k].load(), 1) << k;
  }
}

// The once-a-frame sort: every array in use permuted alike, a stable sort by cell, and bins
// that are exactly what binning the sorted particles gives.
TEST(SortParticlesByCell, PermutesEveryArrayAlikeStablyByCellAndLeavesValidBins) {
  const MacGrid grid(Box2(Vec2(0.0, 0.0), Vec2(1.0, 0.5)), 37, 19);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> ux(0.0, 1.0), uy(0.0, 0.5), uv(-1.0, 1.0);
  for (const bool affine : {false, true}) {
    Particles q;
    q.set_affine_enabled(affine);
    for (int k = 0; k < 2000; ++k) q.push_back(Vec2(ux(rng), uy(rng)), Vec2(uv(rng), uv(rng)));
    if (affine)
      for (Mat2& c : q.affine) c << uv(rng), uv(rng), uv(rng), uv(rng);
    const Particles before = q;
    ParticleBins want_bins;
    bin_particles(grid, before, want_bins);
    ParticleBins bins;
    sort_particles_by_cell(grid, q, bins);
    ASSERT_EQ(q.size(), before.size());
    for (std::size_t k = 0; k < q.size(); ++k) {
      const Index from = want_bins.order[k];  // a stable sort by cell is the bins' order
      EXPECT_EQ(q.position[k], before.position[from]) << k;
      EXPECT_EQ(q.velocity[k], before.velocity[from]) << k;
      if (affine) {
        EXPECT_EQ(q.affine[k], before.affine[from]) << k;
      }
    }
    EXPECT_EQ(q.has_affine(), affine);
    ParticleBins fresh;
    bin_particles(grid, q, fresh);
    EXPECT_EQ(bins.particle_cell, fresh.particle_cell);
    EXPECT_EQ(bins.cell_start, fresh.cell_start);
    EXPECT_EQ(bins.order, fresh.order);
    EXPECT_EQ(bins.occupied, fresh.occupied);
    for (std::size_t k = 0; k < q.size(); ++k) EXPECT_EQ(bins.order[k], static_cast<Index>(k));
  }
}

// Bins binned again (the step's, which rewrite only the starts that change) equal fresh ones
// as a blob wanders, grows, shrinks, empties and comes back, in other rows and columns.
TEST(BinParticles, BinsBinnedAgainEqualFreshOnesAsTheParticlesMoveComeAndGo) {
  const MacGrid grid(Box2(Vec2(0.0, 0.0), Vec2(1.0, 0.5)), 37, 19);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleBins reused;
  for (int round = 0; round < 40; ++round) {
    // A blob of 0 to 300 particles somewhere in the box (every fifth round: none).
    const int count = round % 5 == 4 ? 0 : static_cast<int>(300 * u(rng));
    const Vec2 centre(u(rng), 0.5 * u(rng));
    const double radius = 0.02 + 0.3 * u(rng);
    Particles q;
    for (int k = 0; k < count; ++k) {
      const Vec2 x = centre + radius * Vec2(2.0 * u(rng) - 1.0, 2.0 * u(rng) - 1.0);
      q.push_back(Vec2(std::clamp(x.x(), 0.0, 0.999), std::clamp(x.y(), 0.0, 0.499)),
                  Vec2::Zero());
    }
    bin_particles(grid, q, reused);
    ParticleBins fresh;
    bin_particles(grid, q, fresh);
    EXPECT_EQ(reused.cell_start, fresh.cell_start) << "round " << round;
    EXPECT_EQ(reused.order, fresh.order) << "round " << round;
    EXPECT_EQ(reused.occupied, fresh.occupied) << "round " << round;
  }
  // The parallel path (65,536 particles or more) between serial ones, and the same bins on a
  // grid of as many cells in another shape.
  const MacGrid turned(Box2(Vec2(0.0, 0.0), Vec2(0.5, 1.0)), 19, 37);
  for (const int count : {70000, 120, 70000, 0, 300}) {
    for (const MacGrid* g : {&grid, &turned}) {
      Particles q;
      const Box2 box = g->domain();
      for (int k = 0; k < count; ++k)
        q.push_back(Vec2(box.min.x() + 0.999 * u(rng) * box.size().x(),
                         box.min.y() + 0.999 * u(rng) * box.size().y() * (k % 2 ? 0.3 : 1.0)),
                    Vec2::Zero());
      bin_particles(*g, q, reused);
      ParticleBins fresh;
      bin_particles(*g, q, fresh);
      EXPECT_EQ(reused.cell_start, fresh.cell_start) << count;
      EXPECT_EQ(reused.order, fresh.order) << count;
      EXPECT_EQ(reused.occupied, fresh.occupied) << count;
    }
  }
}

TEST(BinParticles, NoParticlesGivesEmptyBins) {
  const MacGrid grid(kUnit, 8, 4);
  ParticleBins bins;
  bins.occupied = {3};  // stale content must be cleared
  bin_particles(grid, Particles{}, bins);
  EXPECT_TRUE(bins.order.empty());
  EXPECT_TRUE(bins.occupied.empty());
  ASSERT_EQ(bins.cell_start.size(), 33u);
  for (Index s : bins.cell_start) EXPECT_EQ(s, 0);
}

}  // namespace
}  // namespace tide
