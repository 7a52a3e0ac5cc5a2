#pragma once
/// @file pixel_font.h
/// A tiny built-in 5x7 pixel font for labels on pictures: digits, '.', '-', '=', 's', 'm',
/// 't' and ' '. Any other character is drawn as a hollow box, so a missing glyph shows.

#include <string_view>

#include "image.h"

namespace surge::render {

inline constexpr int kGlyphWidth = 5;    ///< Glyph cell width (font pixels).
inline constexpr int kGlyphHeight = 7;   ///< Glyph cell height (font pixels).
inline constexpr int kGlyphAdvance = 6;  ///< Horizontal advance per character (font pixels).

/// Width in image pixels of `text` drawn at `scale` image pixels per font pixel.
int textWidth(std::string_view text, int scale);

/// Draws `text` with its top-left corner at (x, y) (image pixels), each font pixel a
/// scale x scale square of `ink`. Clipped to the image.
void drawText(Image& image, int x, int y, std::string_view text, Rgba ink, int scale);

}  // namespace surge::render
