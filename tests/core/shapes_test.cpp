#include "core/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"

namespace tide {
namespace {

constexpr double kEps = 1e-14;

Shape unit_triangle() { return Shape::polygon({{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}}); }

// An L: the square [0,2]^2 without its top-right quarter [1,2]^2.
Shape l_shape() {
  return Shape::polygon({{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}, {1.0, 1.0}, {1.0, 2.0}, {0.0, 2.0}});
}

TEST(Shape, BoxSignedDistanceIsExactInsideOutsideAndAtCorners) {
  const Shape box = Shape::box({0.0, 0.0}, {2.0, 1.0});
  EXPECT_NEAR(box.signed_distance({1.0, 0.5}), -0.5, kEps);   // centre: nearest walls y=0, y=1
  EXPECT_NEAR(box.signed_distance({0.3, 0.6}), -0.3, kEps);   // nearest wall x = 0
  EXPECT_NEAR(box.signed_distance({1.9, 0.5}), -0.1, 1e-15);  // nearest wall x = 2
  EXPECT_NEAR(box.signed_distance({3.0, 0.5}), 1.0, kEps);    // beside a face
  EXPECT_NEAR(box.signed_distance({1.0, -0.25}), 0.25, kEps);
  EXPECT_NEAR(box.signed_distance({3.0, 2.0}), std::sqrt(2.0), kEps);  // beyond a corner
  EXPECT_NEAR(box.signed_distance({-3.0, -4.0}), 5.0, kEps);
  EXPECT_EQ(box.signed_distance({0.0, 0.5}), 0.0);  // on a face
  EXPECT_EQ(box.signed_distance({2.0, 1.0}), 0.0);  // on a corner
  EXPECT_TRUE(box.contains({1.0, 0.5}));
  EXPECT_FALSE(box.contains({0.0, 0.5}));  // the boundary is not inside
  EXPECT_EQ(box.kind(), Shape::Kind::kBox);
  EXPECT_EQ(box.box_min(), Vec2(0.0, 0.0));
  EXPECT_EQ(box.box_max(), Vec2(2.0, 1.0));
}

TEST(Shape, CircleSignedDistanceIsDistanceToCentreMinusRadius) {
  const Shape circle = Shape::circle({1.0, 2.0}, 0.5);
  EXPECT_NEAR(circle.signed_distance({1.0, 2.0}), -0.5, kEps);
  EXPECT_NEAR(circle.signed_distance({1.2, 2.0}), -0.3, kEps);
  EXPECT_NEAR(circle.signed_distance({1.0, 3.0}), 0.5, kEps);
  EXPECT_NEAR(circle.signed_distance({4.0, 6.0}), 4.5, kEps);
  EXPECT_EQ(circle.signed_distance({1.5, 2.0}), 0.0);
  EXPECT_EQ(circle.kind(), Shape::Kind::kCircle);
  EXPECT_EQ(circle.center(), Vec2(1.0, 2.0));
  EXPECT_EQ(circle.radius(), 0.5);
}

TEST(Shape, PolygonSignedDistanceOfTriangleMatchesHandComputedValues) {
  const Shape tri = unit_triangle();
  EXPECT_NEAR(tri.signed_distance({0.25, 0.25}), -0.25, kEps);  // legs nearer than hypotenuse
  EXPECT_NEAR(tri.signed_distance({0.4, 0.4}), -0.2 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(tri.signed_distance({1.0, 1.0}), 1.0 / std::sqrt(2.0), kEps);  // off hypotenuse
  EXPECT_NEAR(tri.signed_distance({-1.0, -1.0}), std::sqrt(2.0), kEps);      // vertex region
  EXPECT_NEAR(tri.signed_distance({0.5, -2.0}), 2.0, kEps);                  // below the base
  EXPECT_NEAR(tri.signed_distance({3.0, 0.0}), 2.0, kEps);  // on the base's line, past a vertex
  EXPECT_EQ(tri.signed_distance({0.5, 0.0}), 0.0);
  EXPECT_EQ(tri.signed_distance({0.0, 1.0}), 0.0);
  EXPECT_EQ(tri.kind(), Shape::Kind::kPolygon);
  EXPECT_EQ(tri.vertices().size(), 3u);
}

TEST(Shape, PolygonSignIsIndependentOfOrientation) {
  const Shape ccw = unit_triangle();
  const Shape cw = Shape::polygon({{0.0, 0.0}, {0.0, 1.0}, {1.0, 0.0}});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-0.5, 1.5);
  for (int k = 0; k < 500; ++k) {
    const Vec2 x(coord(rng), coord(rng));
    EXPECT_NEAR(ccw.signed_distance(x), cw.signed_distance(x), 1e-15);
  }
}

TEST(Shape, NonConvexPolygonIsOutsideInItsNotch) {
  const Shape l = l_shape();
  EXPECT_NEAR(l.signed_distance({1.5, 1.5}), 0.5, kEps);   // in the removed quarter
  EXPECT_NEAR(l.signed_distance({1.8, 1.2}), 0.2, kEps);   // notch, nearest the edge y = 1
  EXPECT_NEAR(l.signed_distance({0.5, 1.5}), -0.5, kEps);  // upper arm
  EXPECT_NEAR(l.signed_distance({1.5, 0.5}), -0.5, kEps);  // right arm
  // Near the reflex corner (1, 1) the nearest boundary point is the vertex itself.
  EXPECT_NEAR(l.signed_distance({0.9, 0.9}), -std::sqrt(0.02), kEps);
  // Rays through the reflex vertex's height must not flip the parity.
  EXPECT_LT(l.signed_distance({0.5, 1.0}), 0.0);
  EXPECT_GT(l.signed_distance({-0.5, 1.0}), 0.0);
  EXPECT_GT(l.signed_distance({2.5, 1.0}), 0.0);
}

TEST(Shape, PolygonOfRectangleEqualsBoxOnRandomPoints) {
  const Vec2 lo(-0.7, 0.2);
  const Vec2 hi(1.3, 0.9);
  const Shape box = Shape::box(lo, hi);
  const Shape ccw = Shape::polygon({lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}});
  const Shape cw = Shape::polygon({lo, {lo.x(), hi.y()}, hi, {hi.x(), lo.y()}});
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> coord(-2.0, 2.5);
  for (int k = 0; k < 5000; ++k) {
    const Vec2 x(coord(rng), coord(rng));
    const double expected = box.signed_distance(x);
    ASSERT_NEAR(ccw.signed_distance(x), expected, 1e-12) << "at " << x.transpose();
    ASSERT_NEAR(cw.signed_distance(x), expected, 1e-12) << "at " << x.transpose();
  }
}

TEST(Shape, UnionIsMinimumOfParts) {
  const Shape a = Shape::circle({0.0, 0.0}, 1.0);
  const Shape b = Shape::circle({1.5, 0.0}, 1.0);
  const Shape u = Shape::union_of({a, b});
  EXPECT_EQ(u.kind(), Shape::Kind::kUnion);
  EXPECT_EQ(u.parts().size(), 2u);
  EXPECT_NEAR(u.signed_distance({0.0, 0.0}), -1.0, kEps);  // a's centre
  EXPECT_NEAR(u.signed_distance({1.5, 0.0}), -1.0, kEps);  // b's centre
  EXPECT_NEAR(u.signed_distance({0.75, 0.0}), -0.25, kEps);
  EXPECT_NEAR(u.signed_distance({-3.0, 0.0}), 2.0, kEps);  // exact outside a union
  EXPECT_NEAR(u.signed_distance({0.0, -1.0}), 0.0, kEps);  // on a's boundary, outside b
  EXPECT_LT(u.signed_distance({1.0, 0.0}), 0.0);           // a's boundary inside b
}

TEST(Shape, IntersectionIsMaximumOfParts) {
  const Shape a = Shape::circle({0.0, 0.0}, 1.0);
  const Shape b = Shape::circle({1.5, 0.0}, 1.0);
  const Shape lens = Shape::intersection_of({a, b});
  EXPECT_EQ(lens.kind(), Shape::Kind::kIntersection);
  EXPECT_NEAR(lens.signed_distance({0.75, 0.0}), -0.25, kEps);  // exact inside an intersection
  EXPECT_NEAR(lens.signed_distance({0.0, 0.0}), 0.5, kEps);     // in a only
  EXPECT_NEAR(lens.signed_distance({1.0, 0.0}), 0.0, kEps);     // a's boundary inside b
  EXPECT_NEAR(lens.signed_distance({0.5, 0.0}), 0.0, kEps);     // b's boundary inside a
  EXPECT_GT(lens.signed_distance({0.75, 1.0}), 0.0);
  EXPECT_GT(lens.signed_distance({5.0, 0.0}), 0.0);
}

TEST(Shape, DifferenceRemovesEveryLaterPart) {
  const Shape box = Shape::box({0.0, 0.0}, {4.0, 2.0});
  const Shape hole1 = Shape::circle({1.0, 1.0}, 0.5);
  const Shape hole2 = Shape::circle({3.0, 1.0}, 0.5);
  const Shape d = Shape::difference_of({box, hole1, hole2});
  EXPECT_EQ(d.kind(), Shape::Kind::kDifference);
  EXPECT_NEAR(d.signed_distance({1.0, 1.0}), 0.5, kEps);   // centre of the first hole
  EXPECT_NEAR(d.signed_distance({3.0, 1.0}), 0.5, kEps);   // centre of the second hole
  EXPECT_NEAR(d.signed_distance({1.5, 1.0}), 0.0, kEps);   // hole boundary: the zero set
  EXPECT_NEAR(d.signed_distance({2.0, 1.0}), -0.5, kEps);  // between the holes
  EXPECT_NEAR(d.signed_distance({2.0, 0.1}), -0.1, kEps);  // near the bottom wall
  EXPECT_NEAR(d.signed_distance({5.0, 1.0}), 1.0, kEps);   // outside the box
  EXPECT_TRUE(d.contains({0.2, 0.2}));
  EXPECT_FALSE(d.contains({1.1, 1.1}));
}

TEST(Shape, InvertedBoxIsAContainer) {
  const Shape box = Shape::box({0.0, 0.0}, {2.0, 1.0});
  const Shape walls = box.inverted();
  EXPECT_TRUE(walls.is_inverted());
  EXPECT_FALSE(box.is_inverted());
  EXPECT_NEAR(walls.signed_distance({1.0, 0.5}), 0.5, kEps);   // the interior is free space
  EXPECT_NEAR(walls.signed_distance({3.0, 0.5}), -1.0, kEps);  // beyond a wall is solid
  EXPECT_FALSE(walls.contains({1.0, 0.5}));
  EXPECT_TRUE(walls.contains({-0.1, 0.5}));
  EXPECT_FALSE(walls.bounds().has_value());
  // Inverting twice gives the original shape back.
  const Shape again = walls.inverted();
  EXPECT_FALSE(again.is_inverted());
  EXPECT_EQ(again.signed_distance({0.3, 0.6}), box.signed_distance({0.3, 0.6}));
  EXPECT_TRUE(again.bounds().has_value());
}

TEST(Shape, InvertedPartsCombineWithTheirOwnSign) {
  // A tank (inverted box) with a solid circle: union of the two solids.
  const Shape tank = Shape::box({0.0, 0.0}, {4.0, 4.0}).inverted();
  const Shape rock = Shape::circle({2.0, 2.0}, 1.0);
  const Shape solid = Shape::union_of({tank, rock});
  EXPECT_NEAR(solid.signed_distance({2.0, 2.0}), -1.0, kEps);
  EXPECT_NEAR(solid.signed_distance({0.4, 2.0}), 0.4, kEps);  // free, nearer the wall than rock
  EXPECT_NEAR(solid.signed_distance({-1.0, 2.0}), -1.0, kEps);
  EXPECT_FALSE(solid.bounds().has_value());
}

TEST(Shape, NormalOfCircleIsRadialDirection) {
  const Vec2 c(0.5, -0.25);
  const Shape circle = Shape::circle(c, 0.3);
  for (const Vec2& x :
       {Vec2(1.0, -0.25), Vec2(0.5, 0.4), Vec2(0.2, -0.1), Vec2(-2.0, 3.0), Vec2(0.6, -0.2)}) {
    const Vec2 n = circle.normal(x, 1e-6);
    const Vec2 radial = (x - c).normalized();
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    EXPECT_NEAR(n.x(), radial.x(), 1e-6) << "at " << x.transpose();
    EXPECT_NEAR(n.y(), radial.y(), 1e-6) << "at " << x.transpose();
  }
}

TEST(Shape, NormalOfBoxFacesIsTheAxisAndOfContainerPointsInward) {
  const Shape box = Shape::box({0.0, 0.0}, {2.0, 1.0});
  const Vec2 right = box.normal({2.5, 0.5}, 1e-4);
  EXPECT_NEAR(right.x(), 1.0, 1e-12);
  EXPECT_NEAR(right.y(), 0.0, 1e-12);
  const Vec2 bottom = box.normal({1.0, 0.1}, 1e-4);  // inside, nearest wall y = 0
  EXPECT_NEAR(bottom.x(), 0.0, 1e-12);
  EXPECT_NEAR(bottom.y(), -1.0, 1e-12);
  // For the container the outward normal of the solid points into the free interior.
  const Vec2 wall = box.inverted().normal({1.0, 0.1}, 1e-4);
  EXPECT_NEAR(wall.y(), 1.0, 1e-12);
}

TEST(Shape, NormalIsZeroWhereTheGradientVanishes) {
  const Shape circle = Shape::circle({1.0, 1.0}, 0.5);
  EXPECT_EQ(circle.normal({1.0, 1.0}, 1e-3), Vec2::Zero());  // the centre
  const Shape box = Shape::box({-1.0, -1.0}, {1.0, 1.0});
  EXPECT_EQ(box.normal({0.0, 0.0}, 1e-3), Vec2::Zero());  // the medial-axis crossing
}

TEST(Shape, BoundsOfPrimitivesAreTheirTightBoxes) {
  const auto box = Shape::box({-1.0, 2.0}, {3.0, 5.0}).bounds();
  ASSERT_TRUE(box.has_value());
  EXPECT_EQ(box->min, Vec2(-1.0, 2.0));
  EXPECT_EQ(box->max, Vec2(3.0, 5.0));

  const auto circle = Shape::circle({1.0, 2.0}, 0.5).bounds();
  ASSERT_TRUE(circle.has_value());
  EXPECT_EQ(circle->min, Vec2(0.5, 1.5));
  EXPECT_EQ(circle->max, Vec2(1.5, 2.5));

  const auto l = l_shape().bounds();
  ASSERT_TRUE(l.has_value());
  EXPECT_EQ(l->min, Vec2(0.0, 0.0));
  EXPECT_EQ(l->max, Vec2(2.0, 2.0));
}

TEST(Shape, BoundsOfCombinationsFollowTheirParts) {
  const Shape a = Shape::box({0.0, 0.0}, {2.0, 2.0});
  const Shape b = Shape::circle({3.0, 1.0}, 1.5);  // bounds [1.5, 4.5] x [-0.5, 2.5]
  const Shape free_space = Shape::box({-10.0, -10.0}, {10.0, 10.0}).inverted();

  const auto u = Shape::union_of({a, b}).bounds();
  ASSERT_TRUE(u.has_value());
  EXPECT_EQ(u->min, Vec2(0.0, -0.5));
  EXPECT_EQ(u->max, Vec2(4.5, 2.5));
  EXPECT_FALSE(Shape::union_of({a, free_space}).bounds().has_value());

  const auto i = Shape::intersection_of({a, b}).bounds();
  ASSERT_TRUE(i.has_value());
  EXPECT_EQ(i->min, Vec2(1.5, 0.0));
  EXPECT_EQ(i->max, Vec2(2.0, 2.0));
  // An unbounded part does not widen an intersection; only all-unbounded parts are unbounded.
  const auto i2 = Shape::intersection_of({free_space, a}).bounds();
  ASSERT_TRUE(i2.has_value());
  EXPECT_EQ(i2->min, Vec2(0.0, 0.0));
  EXPECT_EQ(i2->max, Vec2(2.0, 2.0));
  EXPECT_FALSE(Shape::intersection_of({free_space, free_space}).bounds().has_value());
  // Disjoint parts give a degenerate (never inverted) box.
  const auto empty = Shape::intersection_of({a, Shape::box({5.0, 5.0}, {6.0, 6.0})}).bounds();
  ASSERT_TRUE(empty.has_value());
  EXPECT_LE(empty->min.x(), empty->max.x());
  EXPECT_LE(empty->min.y(), empty->max.y());

  const auto d = Shape::difference_of({a, b}).bounds();
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->min, Vec2(0.0, 0.0));
  EXPECT_EQ(d->max, Vec2(2.0, 2.0));
  EXPECT_FALSE(Shape::difference_of({free_space, a}).bounds().has_value());

  EXPECT_FALSE(Shape::union_of({a, b}).inverted().bounds().has_value());
}

TEST(Shape, BoundsContainEveryInsidePoint) {
  const Shape shape = Shape::union_of(
      {l_shape(), Shape::difference_of({Shape::circle({3.0, 3.0}, 1.0), unit_triangle()})});
  const auto bounds = shape.bounds();
  ASSERT_TRUE(bounds.has_value());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> coord(-2.0, 6.0);
  int inside = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec2 x(coord(rng), coord(rng));
    if (shape.contains(x)) {
      ++inside;
      EXPECT_TRUE(bounds->contains(x)) << "at " << x.transpose();
    }
  }
  EXPECT_GT(inside, 100);
}

TEST(Shape, BoxFactoryRejectsEmptyOrNonFiniteBoxes) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Shape::box({0.0, 0.0}, {0.0, 1.0}), InputError);
  EXPECT_THROW(Shape::box({0.0, 0.0}, {1.0, 0.0}), InputError);
  EXPECT_THROW(Shape::box({1.0, 0.0}, {0.0, 1.0}), InputError);
  EXPECT_THROW(Shape::box({0.0, 0.0}, {inf, 1.0}), InputError);
  EXPECT_THROW(Shape::box({nan, 0.0}, {1.0, 1.0}), InputError);
  try {
    Shape::box({0.0, 2.0}, {1.0, 1.0});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("min must be less than max"), std::string::npos)
        << e.what();
  }
}

TEST(Shape, CircleFactoryRejectsNonPositiveOrNonFiniteRadius) {
  EXPECT_THROW(Shape::circle({0.0, 0.0}, 0.0), InputError);
  EXPECT_THROW(Shape::circle({0.0, 0.0}, -1.0), InputError);
  EXPECT_THROW(Shape::circle({0.0, 0.0}, std::numeric_limits<double>::infinity()), InputError);
  EXPECT_THROW(Shape::circle({0.0, 0.0}, std::numeric_limits<double>::quiet_NaN()), InputError);
  EXPECT_NO_THROW(Shape::circle({0.0, 0.0}, 1e-9));
}

TEST(Shape, PolygonFactoryRejectsTooFewVerticesAndZeroArea) {
  EXPECT_THROW(Shape::polygon({}), InputError);
  EXPECT_THROW(Shape::polygon({{0.0, 0.0}, {1.0, 0.0}}), InputError);
  EXPECT_THROW(Shape::polygon({{0.0, 0.0}, {1.0, 1.0}, {2.0, 2.0}}), InputError);  // collinear
  EXPECT_THROW(Shape::polygon({{0.0, 0.0}, {1.0, 0.0}, {1.0, 0.0}, {0.0, 0.0}}), InputError);
  EXPECT_THROW(Shape::polygon({{0.0, 0.0}, {1.0, 0.0}, {0.0, std::nan("")}}), InputError);
  // Tiny but genuine polygons are fine whatever the units.
  EXPECT_NO_THROW(Shape::polygon({{0.0, 0.0}, {1e-6, 0.0}, {0.0, 1e-6}}));
}

// What the polygon factory says is wrong, or "" when it takes the vertices.
std::string polygon_error(const std::vector<Vec2>& vertices) {
  try {
    Shape::polygon(vertices);
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

TEST(Shape, PolygonFactoryRejectsOutlinesThatCrossOrTouchThemselves) {
  // A symmetric figure eight (zero area) and a lopsided one (the two triangles of a user's
  // file, which the even-odd fill had taken).
  EXPECT_NE(polygon_error({{0, 0}, {1, 1}, {1, 0}, {0, 1}}).find("not simple"), std::string::npos);
  const std::string lopsided = polygon_error({{0.6, 0}, {0.95, 0.3}, {0.95, 0}, {0.6, 0.1}});
  EXPECT_NE(lopsided.find("polygon: not simple: the edge from vertex 0 [0.6, 0] and the edge "
                          "from vertex 2 [0.95, 0] cross or touch"),
            std::string::npos)
      << lopsided;
  // An edge that folds back along the one before it, a vertex the outline passes twice, and a
  // vertex on another edge.
  EXPECT_NE(polygon_error({{0, 0}, {2, 0}, {2, 2}, {2, 1}}).find("not simple"), std::string::npos);
  EXPECT_NE(polygon_error({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 1}}).find("not simple"),
            std::string::npos);
  EXPECT_NE(polygon_error({{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}}).find("not simple"),
            std::string::npos);
  // Collinear vertices are still a zero area, also when there are four of them.
  EXPECT_NE(polygon_error({{0, 0}, {1, 0}, {2, 0}, {3, 0}}).find("zero area"), std::string::npos);
  // Simple outlines pass: concave, with collinear vertices along an edge, with a vertex repeated
  // right after itself (or the first repeated at the end), in either orientation.
  EXPECT_EQ(polygon_error({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}), "");
  EXPECT_EQ(polygon_error({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {0, 1}}), "");
  EXPECT_EQ(polygon_error({{0, 0}, {1, 0}, {1, 0}, {0, 1}, {0, 0}}), "");
  EXPECT_EQ(polygon_error({{0, 1}, {1, 0}, {0, 0}}), "");
}

// Random vertices against a brute force over every pair of edges (the parameters of the
// crossing point, not orientations); and star-shaped outlines, simple by construction, with up
// to 400 vertices.
TEST(Shape, PolygonSimplicityAgreesWithABruteForceOverEveryPairOfEdges) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int crossing = 0, simple = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int n = 4 + trial % 6;
    std::vector<Vec2> v(n);
    for (Vec2& x : v) x = Vec2(unit(rng), unit(rng));
    bool crosses = false;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        if (j == i + 1 || (i == 0 && j == n - 1)) continue;
        const Vec2 p = v[i], r = v[(i + 1) % n] - p, q = v[j], s = v[(j + 1) % n] - q;
        const double d = r.x() * s.y() - r.y() * s.x();
        const Vec2 w = q - p;
        const double t = (w.x() * s.y() - w.y() * s.x()) / d;
        const double u = (w.x() * r.y() - w.y() * r.x()) / d;
        crosses = crosses || (t >= 0 && t <= 1 && u >= 0 && u <= 1);
      }
    (crosses ? crossing : simple) += 1;
    const std::string error = polygon_error(v);
    EXPECT_EQ(error.find("not simple") != std::string::npos, crosses) << trial << ": " << error;
  }
  EXPECT_GT(crossing, 1000);
  EXPECT_GT(simple, 500);
  for (const int n : {3, 5, 17, 100, 400}) {
    std::vector<Vec2> v;
    for (int k = 0; k < n; ++k) {
      const double angle = 2.0 * M_PI * (k + 0.9 * unit(rng)) / n, radius = 0.2 + unit(rng);
      v.emplace_back(radius * std::cos(angle), radius * std::sin(angle));
    }
    EXPECT_EQ(polygon_error(v), "") << n;
  }
}

// A comb of 10,000 long horizontal teeth (40,002 vertices): simple, and refused once one tooth
// reaches into the next. Along x nearly every pair of its edges overlaps; the check sweeps along
// y, where they do not (along x: 5.6 s; along y: 20 ms).
TEST(Shape, PolygonSimplicityOfACombWithTenThousandTeeth) {
  auto comb = [](int teeth, double last_tip) {
    std::vector<Vec2> v;
    for (int k = 0; k < teeth; ++k) {  // tooth k spans y in [2k, 2k + 1], x from 0 to 100
      const double y = 2.0 * k, tip = k + 1 == teeth ? last_tip : 100.0;
      v.insert(v.end(), {{1.0, y}, {tip, y}, {tip, y + 1}, {1.0, y + 1}});
    }
    v.insert(v.end(), {{0.0, 2.0 * teeth - 1.0}, {0.0, 0.0}});
    return v;
  };
  EXPECT_EQ(polygon_error(comb(10000, 100.0)), "");
  // The last tooth's tip pulled back past the spine: its edges cross the spine's.
  EXPECT_NE(polygon_error(comb(10000, -1.0)).find("not simple"), std::string::npos);
}

TEST(Shape, CombinationFactoriesRejectTooFewParts) {
  const Shape a = Shape::circle({0.0, 0.0}, 1.0);
  EXPECT_THROW(Shape::union_of({}), InputError);
  EXPECT_THROW(Shape::intersection_of({}), InputError);
  EXPECT_THROW(Shape::difference_of({}), InputError);
  EXPECT_THROW(Shape::difference_of({a}), InputError);
  EXPECT_NO_THROW(Shape::union_of({a}));
  EXPECT_NO_THROW(Shape::intersection_of({a}));
  EXPECT_NEAR(Shape::union_of({a}).signed_distance({2.0, 0.0}), 1.0, kEps);
}

}  // namespace
}  // namespace tide
