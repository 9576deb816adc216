// The picture of a frame, from a known particle layout: fluid colour where particles are, the
// domain's background elsewhere, solids filled, the colour bar running through the map, the
// label in the corner; plus the pieces it is made of (colour maps, ticks, font, PNG files).

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>
#include <vector>

#include "apps/axis_ticks.h"
#include "apps/bitmap_font.h"
#include "apps/colour_map.h"
#include "apps/frame_render.h"
#include "apps/png_file.h"
#include "apps/raster.h"
#include "core/shapes.h"
#include "grids/grid_factory.h"
#include "grids/solid_geometry.h"

namespace tide {
namespace {

constexpr Rgba kViridisLow{68, 1, 84, 255};
constexpr Rgba kViridisHigh{253, 231, 37, 255};

// Lattice of particles at `spacing` over [lo, hi]^2 (cell centres).
void add_block(Vec2 lo, Vec2 hi, double spacing, double value, std::vector<Vec2>& positions,
               std::vector<double>& values) {
  for (double y = lo.y() + 0.5 * spacing; y < hi.y(); y += spacing)
    for (double x = lo.x() + 0.5 * spacing; x < hi.x(); x += spacing) {
      positions.emplace_back(x, y);
      values.push_back(value);
    }
}

struct Picture {
  FrameLayout layout;
  Image image;
  Box2 domain;
  Rgba at_world(double x, double y) const {
    const double px = layout.domain.x0 + (x - domain.min.x()) / domain.size().x() * layout.domain.width();
    const double py = layout.domain.y1 - (y - domain.min.y()) / domain.size().y() * layout.domain.height();
    return image.at(static_cast<int>(px), static_cast<int>(py));
  }
};

int colour_distance(Rgba a, Rgba b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
}

class RenderFrame : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = Box2{Vec2(0.0, 0.0), Vec2(2.0, 1.0)};
    add_block(Vec2(0.2, 0.2), Vec2(0.6, 0.6), 0.01, 0.0, positions_, values_);  // at rest
    add_block(Vec2(1.2, 0.5), Vec2(1.5, 0.8), 0.01, 3.0, positions_, values_);  // at the top
    solids_ = build_solid_geometry(*make_test_grid(), {Shape::circle(Vec2(1.7, 0.25), 0.15)});
  }
  std::unique_ptr<Grid> make_test_grid() const {
    GridConfig g;
    g.domain = domain_;
    g.resolution = {40, 20};
    return make_grid(g);
  }
  Picture render(int width) const {
    FrameScene scene{.domain = domain_,
                     .solids = &solids_,
                     .positions = positions_,
                     .values = values_,
                     .particle_radius = 0.0075,
                     .scale = ColourScale{ColourMap::kViridis, 0.0, 3.0, "speed [m/s]"},
                     .time = 1.25,
                     .frame = 75};
    return Picture{frame_layout(domain_, width), render_frame(scene, width), domain_};
  }
  Box2 domain_;
  std::vector<Vec2> positions_;
  std::vector<double> values_;
  SolidGeometry solids_;
};

TEST_F(RenderFrame, SizeFollowsWidthAndDomainAspect) {
  const Picture p = render(800);
  EXPECT_EQ(p.image.width, 800);
  EXPECT_EQ(p.image.height, p.layout.height);
  EXPECT_NEAR(p.layout.domain.height() / p.layout.domain.width(), 0.5, 1e-3);
  EXPECT_GT(p.layout.domain.width(), 0.75 * 800);  // the colour bar takes the rest
  EXPECT_GT(p.layout.colour_bar.x0, p.layout.domain.x1);
  EXPECT_LT(p.layout.colour_bar.x1, 800);
}

TEST_F(RenderFrame, FluidColourWhereParticlesAreBackgroundElsewhere) {
  const Picture p = render(800);
  // At a particle's centre its disc covers the pixel whole: exactly the map's colour of its
  // value (between centres, where antialiased edges of same-coloured discs meet, a pixel can be
  // a few levels off, depending on where the pixel grid falls).
  EXPECT_EQ(p.at_world(0.405, 0.405), kViridisLow);
  EXPECT_EQ(p.at_world(0.255, 0.555), kViridisLow);
  EXPECT_EQ(p.at_world(1.355, 0.655), kViridisHigh);
  // Away from particles and solids: the domain's background; outside the domain: the page.
  EXPECT_EQ(p.at_world(1.0, 0.3), kDomainColour);
  EXPECT_EQ(p.at_world(0.4, 0.8), kDomainColour);
  EXPECT_EQ(p.at_world(1.9, 0.9), kDomainColour);
  EXPECT_EQ(p.image.at(2, p.image.height - 3), kPageColour);
  // The collider is filled.
  EXPECT_EQ(p.at_world(1.7, 0.25), kSolidColour);
  EXPECT_EQ(p.at_world(1.7, 0.45), kDomainColour);

  // What is painted below the label is the blocks (0.16 + 0.09 m^2), their rim (the discs reach
  // a quarter spacing beyond the lattice: +3%) and the collider (pi 0.15^2 = 0.0707 m^2).
  int painted = 0, exact = 0;
  const double below_label = p.layout.domain.y0 + 0.15 * p.layout.domain.height();
  for (int y = static_cast<int>(below_label); y < p.layout.domain.y1; ++y)
    for (int x = static_cast<int>(p.layout.domain.x0); x < p.layout.domain.x1; ++x) {
      const Rgba c = p.image.at(x, y);
      if (c != kDomainColour) ++painted;
      if (c == kViridisLow || c == kViridisHigh) ++exact;
    }
  const double m2_per_px = 2.0 / (p.layout.domain.width() * p.layout.domain.height());
  EXPECT_NEAR(painted * m2_per_px, 0.25 * 1.03 + 0.0707, 0.01);
  // Overlapping discs leave no holes: most of the blocks is exactly the fluid colour.
  EXPECT_GT(exact * m2_per_px, 0.9 * 0.25);
}

TEST_F(RenderFrame, ColourBarRunsThroughTheMapWithTicks) {
  const Picture p = render(800);
  const PixelRect& bar = p.layout.colour_bar;
  const int x = static_cast<int>(0.5 * (bar.x0 + bar.x1));
  EXPECT_LE(colour_distance(p.image.at(x, static_cast<int>(bar.y0) + 1), kViridisHigh), 6);
  EXPECT_LE(colour_distance(p.image.at(x, static_cast<int>(bar.y1) - 2), kViridisLow), 6);
  EXPECT_LE(colour_distance(p.image.at(x, static_cast<int>(0.5 * (bar.y0 + bar.y1))),
                            colour_at(ColourMap::kViridis, 0.5)),
            6);
  // Tick marks and labels in ink to the right of the bar (ticks 0, 1, 2, 3), the rotated unit
  // label further right.
  int ink = 0;
  for (int y = static_cast<int>(bar.y0) - 10; y < bar.y1 + 10; ++y)
    for (int xx = static_cast<int>(bar.x1) + 1; xx < p.image.width; ++xx)
      if (p.image.at(xx, y) == kInkColour) ++ink;
  EXPECT_GT(ink, 200);
}

// Tick marks of the colour bar: rows of ink just right of the bar, as runs (one per tick).
int colour_bar_ticks(const Image& image, const PixelRect& bar) {
  int ticks = 0;
  bool in_run = false;
  for (int y = static_cast<int>(bar.y0) - 3; y < bar.y1 + 3; ++y) {
    const bool ink = image.at(static_cast<int>(bar.x1) + 2, y) == kInkColour;
    ticks += ink && !in_run;
    in_run = ink;
  }
  return ticks;
}

TEST_F(RenderFrame, ColourBarTicksStandApartFromTheirLabelsAndThinOutOnAShortBar) {
  // A wide, low domain (as the wave maker's 6 m x 1 m tank) makes a short bar.
  domain_ = Box2{Vec2(0.0, 0.0), Vec2(6.0, 1.0)};
  const Picture low = render(800);
  const PixelRect& bar = low.layout.colour_bar;
  const int s = low.layout.text_scale;
  const int ticks = colour_bar_ticks(low.image, bar);
  EXPECT_GE(ticks, 2);
  EXPECT_LE(ticks, 3);  // 0..3 in five ticks would be 20 px apart at 2 px per glyph row
  // Between the end of each mark (3 px per scale step) and its label, a blank gap of at least
  // two columns: no ink there on any row of the bar's height.
  for (int x = static_cast<int>(bar.x1) + 3 * s + 1; x < bar.x1 + 5 * s; ++x)
    for (int y = static_cast<int>(bar.y0) - 10; y < bar.y1 + 10; ++y)
      EXPECT_NE(low.image.at(x, y), kInkColour) << x << ", " << y;
  // The square-ish fixture's bar keeps its four ticks (0, 1, 2, 3).
  domain_ = Box2{Vec2(0.0, 0.0), Vec2(2.0, 1.0)};
  const Picture tall = render(800);
  EXPECT_EQ(colour_bar_ticks(tall.image, tall.layout.colour_bar), 4);
}

// The colour bar's unit label, in the picture's last column (right margin 8 px per scale
// step): rows [first, last] holding ink, and the count of ink pixels.
struct InkRows {
  int first = -1, last = -1, pixels = 0;
};
InkRows unit_label_ink(const Picture& p) {
  const int s = p.layout.text_scale;
  InkRows ink;
  for (int y = 0; y < p.image.height; ++y)
    for (int x = p.layout.width - 8 * s - kLineHeight * s; x < p.layout.width; ++x)
      if (p.image.at(x, y) == kInkColour) {
        if (ink.first < 0) ink.first = y;
        ink.last = y;
        ++ink.pixels;
      }
  return ink;
}

TEST_F(RenderFrame, TheUnitLabelStaysWholeInsideAPictureLowerThanItIsLong) {
  // The wave maker's tank (6 m x 1 m) at 400 px: a picture 68 px high, a bar of 41 px, and
  // "speed [m/s]", 65 px long: it reaches past the bar's ends and is still drawn whole.
  domain_ = Box2{Vec2(0.0, 0.0), Vec2(6.0, 1.0)};
  const Picture low = render(400);
  ASSERT_EQ(low.layout.text_scale, 1);
  ASSERT_LT(low.layout.colour_bar.height(), text_width("speed [m/s]", 1));
  const InkRows low_ink = unit_label_ink(low);
  EXPECT_GE(low_ink.first, 1);
  EXPECT_LE(low_ink.last, low.image.height - 2);
  // As many pixels as the same label in a picture tall enough for it (nothing cut off).
  domain_ = Box2{Vec2(0.0, 0.0), Vec2(2.0, 1.0)};
  const InkRows whole = unit_label_ink(render(400));
  EXPECT_GT(whole.pixels, 0);
  EXPECT_EQ(low_ink.pixels, whole.pixels);
  // Lower still (12 m x 1 m at 800 px, scale 2: 66 px high, the label 130 px at scale 2), in
  // smaller text, whole again.
  domain_ = Box2{Vec2(0.0, 0.0), Vec2(12.0, 1.0)};
  const Picture lowest = render(800);
  ASSERT_EQ(lowest.layout.text_scale, 2);
  const InkRows lowest_ink = unit_label_ink(lowest);
  EXPECT_GE(lowest_ink.first, 1);
  EXPECT_LE(lowest_ink.last, lowest.image.height - 2);
  EXPECT_EQ(lowest_ink.pixels, whole.pixels);  // scale 1, as in the 400 px pictures
}

TEST_F(RenderFrame, TimeAndFrameLabelInTheTopLeftCorner) {
  const Picture p = render(800);
  int ink = 0;
  for (int y = static_cast<int>(p.layout.domain.y0) + 2; y < p.layout.domain.y0 + 30; ++y)
    for (int x = static_cast<int>(p.layout.domain.x0) + 2; x < p.layout.domain.x0 + 300; ++x)
      if (p.image.at(x, y) == kInkColour) ++ink;
  // "t = 1.250 s   frame 75": 15 glyphs of about 12 inked cells, 2 x 2 px each.
  EXPECT_GT(ink, 15 * 8 * 4);
}

// Ink of the label's text in the domain's top strip, left and right halves.
std::pair<int, int> top_strip_ink(const Picture& p) {
  int left = 0, right = 0;
  const double mid = 0.5 * (p.layout.domain.x0 + p.layout.domain.x1);
  for (int y = static_cast<int>(p.layout.domain.y0) + 2; y < p.layout.domain.y0 + 30; ++y)
    for (int x = static_cast<int>(p.layout.domain.x0) + 2; x < p.layout.domain.x1 - 2; ++x)
      if (p.image.at(x, y) == kInkColour) (x < mid ? left : right) += 1;
  return {left, right};
}

TEST_F(RenderFrame, TheLabelMovesToTheTopRightWhenSprayFillsTheTopLeft) {
  EXPECT_EQ(top_strip_ink(render(800)).second, 0);  // nothing under either corner: left
  // Spray in the top-left corner (under the label's box), none in the top right.
  add_block(Vec2(0.0, 0.9), Vec2(0.4, 1.0), 0.02, 1.0, positions_, values_);
  const auto [left, right] = top_strip_ink(render(800));
  EXPECT_EQ(left, 0);
  EXPECT_GT(right, 15 * 8 * 4);
  // Spray in both corners, more on the right: back to the left. (The right needs fewer than half
  // the left's to take the label: equal spray stays left.)
  add_block(Vec2(1.3, 0.9), Vec2(2.0, 1.0), 0.02, 1.0, positions_, values_);
  const auto [left2, right2] = top_strip_ink(render(800));
  EXPECT_GT(left2, 15 * 8 * 4);
  EXPECT_EQ(right2, 0);
}

TEST_F(RenderFrame, TheLabelMovesOnlyForLessThanHalfTheSprayOnTheRight) {
  add_block(Vec2(0.0, 0.9), Vec2(0.4, 1.0), 0.02, 1.0, positions_, values_);  // 100 on the left
  add_block(Vec2(1.6, 0.9), Vec2(1.84, 1.0), 0.02, 1.0, positions_, values_);  // 60 on the right
  EXPECT_EQ(top_strip_ink(render(800)).second, 0);  // 60 is not under half of 100: left
}

TEST_F(RenderFrame, ANarrowPictureKeepsTheLabelTopLeft) {
  // At 300 px the label takes most of the domain's width: a box moved right would still cover
  // the middle, so it stays where readers look for it.
  add_block(Vec2(0.0, 0.9), Vec2(0.4, 1.0), 0.02, 1.0, positions_, values_);
  const Picture p = render(300);
  int ink_left_edge = 0;
  for (int y = static_cast<int>(p.layout.domain.y0) + 2; y < p.layout.domain.y0 + 15; ++y)
    for (int x = static_cast<int>(p.layout.domain.x0) + 2; x < p.layout.domain.x0 + 30; ++x)
      ink_left_edge += p.image.at(x, y) == kInkColour;
  EXPECT_GT(ink_left_edge, 10);
}

TEST_F(RenderFrame, SmallPicturesStillShowEveryBlock) {
  const Picture p = render(200);
  EXPECT_EQ(p.image.width, 200);
  EXPECT_EQ(p.at_world(0.405, 0.405), kViridisLow);
  EXPECT_EQ(p.at_world(1.355, 0.655), kViridisHigh);
  EXPECT_EQ(p.at_world(1.0, 0.3), kDomainColour);
}

TEST_F(RenderFrame, DivergingMapsGetADarkBackgroundSoThatZeroShows) {
  FrameScene scene{.domain = domain_,
                   .positions = positions_,
                   .values = values_,
                   .particle_radius = 0.0075,
                   .scale = ColourScale{ColourMap::kCoolWarm, -3.0, 3.0, "vorticity [1/s]"}};
  const Picture p{frame_layout(domain_, 800), render_frame(scene, 800), domain_};
  EXPECT_EQ(p.at_world(0.405, 0.405), colour_at(ColourMap::kCoolWarm, 0.5));  // value 0
  EXPECT_EQ(p.at_world(1.355, 0.655), colour_at(ColourMap::kCoolWarm, 1.0));
  EXPECT_EQ(p.at_world(1.0, 0.3), kDarkDomainColour);
  EXPECT_GT(colour_distance(colour_at(ColourMap::kCoolWarm, 0.5), kDarkDomainColour), 300);
}

TEST(Raster, DiscCoverageIsAntialiased) {
  Image image(20, 20, Rgba{255, 255, 255, 255});
  fill_disc(image, Vec2(10.0, 10.0), 4.0, Rgba{0, 0, 0, 255});
  EXPECT_EQ(image.at(10, 10), (Rgba{0, 0, 0, 255}));
  EXPECT_EQ(image.at(1, 1), (Rgba{255, 255, 255, 255}));
  // Coverage 0.5 - d for a pixel centre at signed distance d from the circle (|d| < 0.5).
  EXPECT_EQ(image.at(12, 10).r, 0);  // centre (12.5, 10.5): d = -1.45, fully inside
  for (int x : {13, 14}) {
    const double d = std::hypot(x + 0.5 - 10.0, 0.5) - 4.0;  // -0.46, +0.53
    EXPECT_NEAR(image.at(x, 10).r, 255.0 * (1.0 - std::clamp(0.5 - d, 0.0, 1.0)), 1.0) << x;
  }
  // Total ink equals the disc's area within a few percent.
  double ink = 0.0;
  for (const Rgba& c : image.pixels) ink += (255 - c.r) / 255.0;
  EXPECT_NEAR(ink, 3.14159265 * 16.0, 0.5);
}

TEST(ColourMaps, EndsAndMiddle) {
  EXPECT_EQ(colour_at(ColourMap::kViridis, 0.0), kViridisLow);
  EXPECT_EQ(colour_at(ColourMap::kViridis, 1.0), kViridisHigh);
  EXPECT_EQ(colour_at(ColourMap::kViridis, -3.0), kViridisLow);
  EXPECT_EQ(colour_at(ColourMap::kViridis, 7.0), kViridisHigh);
  // viridis(0.5) = #21918c.
  EXPECT_LE(colour_distance(colour_at(ColourMap::kViridis, 0.5), Rgba{33, 145, 140, 255}), 3);
  // Cool-warm is white-ish grey in the middle and blue / red at the ends.
  const Rgba mid = colour_at(ColourMap::kCoolWarm, 0.5);
  EXPECT_EQ(mid, (Rgba{221, 220, 220, 255}));
  EXPECT_GT(colour_at(ColourMap::kCoolWarm, 0.0).b, 150);
  EXPECT_GT(colour_at(ColourMap::kCoolWarm, 1.0).r, 150);
  // Luminance increases monotonically along viridis (it is perceptually ordered).
  double last = -1.0;
  for (int k = 0; k <= 100; ++k) {
    const Rgba c = colour_at(ColourMap::kViridis, k / 100.0);
    const double y = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(y, last - 0.5) << k;
    last = y;
  }
}

TEST(AxisTicks, NiceStepsAndLabels) {
  AxisTicks t = nice_ticks(0.0, 3.16, 5);
  EXPECT_DOUBLE_EQ(t.step, 1.0);
  EXPECT_EQ(t.values, (std::vector<double>{0.0, 1.0, 2.0, 3.0}));
  t = nice_ticks(-31.6, 31.6, 5);
  EXPECT_DOUBLE_EQ(t.step, 20.0);
  EXPECT_EQ(t.values, (std::vector<double>{-20.0, 0.0, 20.0}));
  t = nice_ticks(0.0, 0.9, 6);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  EXPECT_EQ(t.values.size(), 5u);
  EXPECT_EQ(tick_label(0.4, 0.2), "0.4");
  EXPECT_EQ(tick_label(20.0, 20.0), "20");
  EXPECT_EQ(tick_label(2.5e-5, 5e-6), "2.5e-05");
  EXPECT_EQ(tick_label(1e-6, 1e-6), "1e-06");
  EXPECT_EQ(decade_ticks(3e-7, 2e-2), (std::vector<double>{1e-6, 1e-5, 1e-4, 1e-3, 1e-2}));
}

TEST(BitmapFont, GlyphsHaveInkAndAdvance) {
  EXPECT_EQ(text_width("abc", 2), (3 * kGlyphAdvance - 1) * 2);
  Image image(200, 40, Rgba{255, 255, 255, 255});
  draw_text(image, 1, 1, "0", Rgba{0, 0, 0, 255}, 1);
  int ink = 0;
  for (const Rgba& c : image.pixels) ink += c.r == 0;
  EXPECT_EQ(ink, 19);  // the zero glyph's inked cells
  // Every printable character but the space draws something.
  for (char c = '!'; c <= '~'; ++c) {
    Image one(10, 12, Rgba{255, 255, 255, 255});
    draw_text(one, 0, 0, std::string(1, c), Rgba{0, 0, 0, 255}, 1);
    int n = 0;
    for (const Rgba& px : one.pixels) n += px.r == 0;
    EXPECT_GT(n, 0) << c;
  }
}

TEST(PngFile, RoundTripsPixels) {
  Image image(37, 11, Rgba{1, 2, 3, 255});
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      image.at(x, y) = Rgba{static_cast<std::uint8_t>(7 * x), static_cast<std::uint8_t>(20 * y),
                            static_cast<std::uint8_t>(x * y), 255};
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("tide_png_test_" + std::to_string(::getpid()) + ".png");
  write_png(file, image);
  const Image back = read_png(file);
  std::filesystem::remove(file);
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 11);
  EXPECT_TRUE(back.pixels == image.pixels);
  EXPECT_THROW(read_png(file), std::runtime_error);
}

}  // namespace
}  // namespace tide
