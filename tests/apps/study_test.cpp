// The study's Pareto front (apps/study.h, pareto_front) on a hand-made set whose front is known:
// dominated runs drop out, ties both stay, and a run of another physical model (the case's extra
// overrides) is neither on the front nor able to push a run of the case's own model off it.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "apps/study.h"

namespace tide {
namespace {

TEST(StudyParetoFront, HoldsTheUndominatedRunsOfTheCasesOwnModelOnly) {
  const std::vector<StudyPoint> runs = {
      {1.0, 0.5, false},  // 0: on the front
      {2.0, 0.3, false},  // 1: on the front (more accurate, dearer)
      {2.0, 0.6, false},  // 2: beaten by 0 in both
      {0.5, 0.1, true},   // 3: cheaper and better than all, but another model
      {1.0, 0.5, false},  // 4: ties 0: neither beats the other
      {3.0, 0.3, false},  // 5: as accurate as 1, dearer
  };
  const std::vector<bool> front = pareto_front(runs);
  EXPECT_EQ(front, (std::vector<bool>{true, true, false, false, true, false}));
}

TEST(StudyParetoFront, ARunWithoutAFiniteErrorOrTimeIsOffItAndBeatsNone) {
  const std::vector<StudyPoint> runs = {
      {1.0, NAN, false},       // no error: beaten by none, yet not on the front
      {2.0, 0.3, false},       // on the front
      {INFINITY, 0.1, false},  // no time
  };
  EXPECT_EQ(pareto_front(runs), (std::vector<bool>{false, true, false}));
}

TEST(StudyParetoFront, IsEmptyWithOnlyOtherModelsAndKeepsASingleRun) {
  EXPECT_EQ(pareto_front({{1.0, 0.1, true}, {2.0, 0.2, true}}), (std::vector<bool>{false, false}));
  EXPECT_EQ(pareto_front({{1.0, 0.1, false}}), (std::vector<bool>{true}));
  EXPECT_TRUE(pareto_front({}).empty());
}

}  // namespace
}  // namespace tide
