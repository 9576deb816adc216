#pragma once
// A small built-in bitmap font (Tide's own, 5 x 7 capitals with two rows for descenders) for the
// labels of rendered frames and plots: printable ASCII, anything else drawn as '?'. Scaled by an
// integer factor, so text stays crisp; no antialiasing is needed for axis-aligned squares.

#include <string_view>

#include "apps/image.h"

namespace tide {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphAdvance = 6;    // width plus one column of spacing
inline constexpr int kGlyphCapHeight = 7;  // rows above the baseline
inline constexpr int kGlyphHeight = 9;     // with descenders
inline constexpr int kLineHeight = 11;

enum class TextDirection {
  kHorizontal,  // left to right
  kUp,          // rotated 90 degrees counter-clockwise: bottom to top (vertical axis labels)
};

// Width [px] of `text` along its direction at `scale` (advance per glyph, no trailing space).
int text_width(std::string_view text, int scale);

// Draws `text` with the top-left of its first glyph's cell at (x, y) (horizontal), or with the
// bottom-left at (x, y) for kUp (the glyph tops then face left). Returns the width drawn.
int draw_text(Image& image, int x, int y, std::string_view text, Rgba colour, int scale,
              TextDirection direction = TextDirection::kHorizontal);

}  // namespace tide
