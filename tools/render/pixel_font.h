#pragma once
/// @file pixel_font.h
/// A tiny built-in 5x7 pixel font for labels on pictures: digits, lower-case letters and
/// ". , : - + = / ( )" and space. Any other character (upper case included) is drawn as a
/// hollow box, so a missing glyph shows.

#include <string_view>

#include "image.h"

namespace surge::render {

inline constexpr int kGlyphWidth = 5;    ///< Glyph cell width (font pixels).
inline constexpr int kGlyphHeight = 7;   ///< Glyph cell height (font pixels), baseline at its bottom.
inline constexpr int kGlyphDescent = 2;  ///< Rows below the cell that g, j, p, q, y and ',' reach.
inline constexpr int kGlyphAdvance = 6;  ///< Horizontal advance per character (font pixels).

/// Width in image pixels of `text` drawn at `scale` image pixels per font pixel.
int textWidth(std::string_view text, int scale);

/// Draws `text` with its cell's top-left corner at (x, y) (image pixels), each font pixel a
/// scale x scale square of `ink`; descenders reach kGlyphDescent * scale pixels below the
/// cell. Clipped to the image.
void drawText(Image& image, int x, int y, std::string_view text, Rgba ink, int scale);

}  // namespace surge::render
