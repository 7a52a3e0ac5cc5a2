#pragma once
/// @file annotations.h
/// Labels drawn on particle pictures: a scale bar of a round length and the simulated time.

#include "image.h"

namespace surge::render {

/// The largest "round" length (1, 2 or 5 times a power of ten, metre) not above
/// `maxMetres` (> 0). E.g. 0.7 -> 0.5, 3 -> 2, 12 -> 10.
double roundLength(double maxMetres);

/// Draws a horizontal scale bar with end ticks, `maxPixels` long at most, labelled
/// "<length> m", its top-left corner at (x, y). `pixelsPerMetre` is the picture's scale;
/// `textScale` the font magnification. The bar is as tall as the text.
void drawScaleBar(Image& image, int x, int y, double pixelsPerMetre, int maxPixels, Rgba ink, int textScale);

/// Draws "t = <seconds> s" (two decimals) with its top-right corner at (right, y).
void drawTimeLabel(Image& image, int right, int y, double seconds, Rgba ink, int textScale);

}  // namespace surge::render
