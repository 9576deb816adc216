// MIC(0) (solvers/mic0_pcg_solver.h) in both elimination orders, on the pressure Laplacian of a
// pool and a drop (a free surface off the grid lines), with a fractional circular collider
// except in the first test.
// - Known answer: with the full modification (tuning 1, no safety fallback) L L^T has A's row
//   sums in any elimination order of a 5-point matrix (the fill it drops never lands on an
//   entry of the pattern: no two neighbours of a cell are neighbours), so M^-1 A 1 = 1 and PCG
//   solves A x = A 1 in one iteration. Without the collider: its small face fractions can take
//   a full-MIC pivot to zero or below, where the fallback (rightly) breaks the identity.
// - The twisted order keeps the natural order's iteration count (it drops no coupling), where
//   two independent blocks do not.
// - The result is the same bit for bit at 1 and 2 threads, also where the two threads of a
//   team run the PCG's iterations as two halves (solvers/pcg.h, iterate_on_thread_pair).

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "core/fork_join_team.h"
#include "core/parallel.h"
#include "grids/mac_grid.h"
#include "grids/solid_geometry.h"
#include "solvers/mic0_pcg_solver.h"
#include "solvers/pressure_projection.h"
#include "solvers/solver_test_util.h"

namespace tide {
namespace {

struct PoolSystem {
  MacGrid grid;
  SparseMatrix a;
};

PoolSystem pool_system(Index n, bool collider = true) {
  PoolSystem s{MacGrid(Box2{Vec2(0.0, 0.0), Vec2(1.0, 1.0)}, n, n), {}};
  std::vector<Shape> colliders;
  if (collider) colliders.push_back(Shape::circle(Vec2(0.7, 0.2), 0.1));
  const SolidGeometry solids = build_solid_geometry(s.grid, std::move(colliders));
  s.a = assemble_fluid_laplacian(s.grid, solids, testing::phi_of(s.grid, testing::pool_and_drop()),
                                 0.01)
            .matrix;
  return s;
}

// b = A x* for a smooth x* over the unknowns.
Eigen::VectorXd smooth_rhs(const SparseMatrix& a) {
  Eigen::VectorXd x(a.rows());
  for (Index i = 0; i < a.rows(); ++i) x[i] = std::sin(0.01 * i) + 0.3 * std::cos(0.003 * i * i);
  return a * x;
}

SolveReport solve(const SparseMatrix& a, const Eigen::VectorXd& b, Mic0Params params,
                  double tolerance, int max_iterations, Eigen::VectorXd& x) {
  Mic0PcgSolver solver(
      LinearSolverConfig{.name = "mic0", .tolerance = tolerance, .max_iterations = max_iterations},
      params);
  x = Eigen::VectorXd::Zero(a.rows());
  return solver.solve(a, b, x);
}

TEST(Mic0, FullModificationSolvesTheConstantInOneIteration) {
  const PoolSystem s = pool_system(64, /*collider=*/false);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(s.a.rows());
  const Eigen::VectorXd b = s.a * ones;
  for (bool twisted : {false, true}) {
    Eigen::VectorXd x;
    const SolveReport r =
        solve(s.a, b, Mic0Params{.tuning = 1.0, .safety = 0.0, .twisted = twisted}, 1e-10, 1, x);
    EXPECT_TRUE(r.converged) << "twisted " << twisted << ": residual " << r.residual;
    EXPECT_EQ(r.iterations, 1);
    EXPECT_LT((x - ones).lpNorm<Eigen::Infinity>(), 1e-10) << "twisted " << twisted;
  }
}

TEST(Mic0, TwistedOrderKeepsTheNaturalIterationCount) {
  const PoolSystem s = pool_system(160);
  const Eigen::VectorXd b = smooth_rhs(s.a);
  Eigen::VectorXd x;
  const SolveReport natural = solve(s.a, b, Mic0Params{.twisted = false}, 1e-8, 1000, x);
  const SolveReport twisted = solve(s.a, b, Mic0Params{.twisted = true}, 1e-8, 1000, x);
  EXPECT_LE((b - s.a * x).norm() / b.norm(), 1.01e-8);
  const SolveReport blocks = solve(s.a, b, Mic0Params{.blocks = 2, .twisted = false}, 1e-8, 1000, x);
  ASSERT_TRUE(natural.converged && twisted.converged && blocks.converged);
  std::printf("iterations to 1e-8 on %ld unknowns: natural %d, twisted %d, two blocks %d\n",
              static_cast<long>(s.a.rows()), natural.iterations, twisted.iterations,
              blocks.iterations);
  EXPECT_LE(twisted.iterations, natural.iterations * 1.1);
  EXPECT_GT(blocks.iterations, twisted.iterations * 1.2);
}

TEST(Mic0, SameBitsAtOneAndTwoThreads) {
  const PoolSystem s = pool_system(256);  // ~28,000 rows: the sweeps' halves run at once
  const Eigen::VectorXd b = smooth_rhs(s.a);
  for (int blocks : {1, 3}) {
    Eigen::VectorXd one, two;
    {
      ThreadLimit limit(1);
      solve(s.a, b, Mic0Params{.blocks = blocks}, 1e-10, 1000, one);
    }
    {
      ThreadLimit limit(2);
      solve(s.a, b, Mic0Params{.blocks = blocks}, 1e-10, 1000, two);
    }
    ASSERT_EQ(one.size(), two.size());
    for (Index i = 0; i < one.size(); ++i) ASSERT_EQ(one[i], two[i]) << "blocks " << blocks << " row " << i;
  }
}

TEST(Mic0, SameBitsWhenATeamOfTwoRunsTheIterationsAsTwoHalves) {
  // Systems from 2,100 to 28,000 rows, so the halves' split falls at different places in the
  // PCG's blocks of rows (a block holding rows of both halves included), natural order (no
  // halves) against twisted.
  for (Index n : {72, 97, 150, 256}) {
    const PoolSystem s = pool_system(n);
    const Eigen::VectorXd b = smooth_rhs(s.a);
    for (bool twisted : {true, false}) {
      Eigen::VectorXd one, two;
      SolveReport report_one, report_two;
      {
        ThreadLimit limit(1);
        report_one = solve(s.a, b, Mic0Params{.twisted = twisted}, 1e-10, 1000, one);
      }
      {
        ThreadLimit limit(2);
        TeamRegion region;
        ASSERT_NE(ForkJoinTeam::current(), nullptr);
        for (int k = 0; k < 100000 && !ForkJoinTeam::current()->helpers_running(); ++k)
          std::this_thread::sleep_for(std::chrono::microseconds(100));
        ASSERT_TRUE(ForkJoinTeam::current()->helpers_running());
        report_two = solve(s.a, b, Mic0Params{.twisted = twisted}, 1e-10, 1000, two);
      }
      ASSERT_GT(s.a.rows(), 2048) << "too small for the halves";
      EXPECT_EQ(report_one.iterations, report_two.iterations);
      EXPECT_EQ(report_one.residual, report_two.residual);
      ASSERT_EQ(one.size(), two.size());
      for (Index i = 0; i < one.size(); ++i)
        ASSERT_EQ(one[i], two[i]) << n << " cells, twisted " << twisted << ", row " << i;
    }
  }
}

}  // namespace
}  // namespace tide
