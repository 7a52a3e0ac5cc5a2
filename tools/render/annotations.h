#pragma once
/// @file annotations.h
/// Labels drawn on particle pictures: a scale bar of a round length, the simulated time and
/// a colour scale.

#include <string>
#include <string_view>

#include "image.h"

namespace surge::render {

/// The largest "round" length (1, 2 or 5 times a power of ten, metre) not above
/// `maxMetres` (> 0). E.g. 0.7 -> 0.5, 3 -> 2, 12 -> 10.
double roundLength(double maxMetres);

/// Draws a horizontal scale bar with end ticks, `maxPixels` long at most, labelled
/// "<length> m", its top-left corner at (x, y). `pixelsPerMetre` is the picture's scale;
/// `textScale` the font magnification. The bar is as tall as the text.
void drawScaleBar(Image& image, int x, int y, double pixelsPerMetre, int maxPixels, Rgba ink, int textScale);

/// "t = <seconds> s", two decimals.
std::string timeText(double seconds);

/// Draws timeText(seconds) with its top-right corner at (right, y).
void drawTimeLabel(Image& image, int right, int y, double seconds, Rgba ink, int textScale);

/// Height in pixels of drawColorBar's drawing for a bar `thickness` pixels thick.
int colorBarHeight(int thickness, int textScale);

/// Draws a colour scale for values from 0 to `maxValue` (> 0): `label` (e.g. "speed m/s"),
/// then a bar `length` x `thickness` pixels filled with rampColor from 0 at its left to
/// `maxValue` at its right, outlined in `ink`, with ticks and numbers below it every round
/// step (roundLength of a quarter of the range). Its top-left corner is at (x, y); returns
/// its width in pixels.
int drawColorBar(Image& image, int x, int y, int length, int thickness, double maxValue, std::string_view label,
                 Rgba ink, int textScale);

}  // namespace surge::render
