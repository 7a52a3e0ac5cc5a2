#include "annotations.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "color_ramp.h"
#include "pixel_font.h"

namespace surge::render {

double roundLength(double maxMetres) {
  const double decade = std::pow(10.0, std::floor(std::log10(maxMetres)));
  for (double mantissa : {5.0, 2.0, 1.0})
    if (mantissa * decade <= maxMetres * (1.0 + 1e-12)) return mantissa * decade;
  return decade;
}

void drawScaleBar(Image& image, int x, int y, double pixelsPerMetre, int maxPixels, Rgba ink, int textScale) {
  if (maxPixels < 2 || !(pixelsPerMetre > 0.0)) return;
  const double metres = roundLength(maxPixels / pixelsPerMetre);
  const int length = static_cast<int>(std::lround(metres * pixelsPerMetre));
  const int height = kGlyphHeight * textScale;
  const int thickness = std::max(2, textScale);
  // Bar along the vertical middle, ticks at both ends over the full text height.
  const int barTop = y + (height - thickness) / 2;
  image.fillRect(x, barTop, x + length, barTop + thickness, ink);
  image.fillRect(x, y, x + thickness, y + height, ink);
  image.fillRect(x + length - thickness, y, x + length, y + height, ink);
  char label[32];
  std::snprintf(label, sizeof label, "%g m", metres);
  drawText(image, x + length + 3 * kGlyphAdvance * textScale / 2, y, label, ink, textScale);
}

std::string timeText(double seconds) {
  char label[48];
  std::snprintf(label, sizeof label, "t = %.2f s", seconds);
  return label;
}

void drawTimeLabel(Image& image, int right, int y, double seconds, Rgba ink, int textScale) {
  const std::string label = timeText(seconds);
  drawText(image, right - textWidth(label, textScale), y, label, ink, textScale);
}

namespace {
int tickLength(int textScale) { return 3 * textScale; }
}  // namespace

int colorBarHeight(int thickness, int textScale) {
  return thickness + tickLength(textScale) + textScale + kGlyphHeight * textScale;
}

int drawColorBar(Image& image, int x, int y, int length, int thickness, double maxValue, std::string_view label,
                 Rgba ink, int textScale) {
  if (length < 2 || !(maxValue > 0.0)) return 0;
  const int labelWidth = textWidth(label, textScale);
  const int labelGap = label.empty() ? 0 : 2 * kGlyphAdvance * textScale;
  drawText(image, x, y + (thickness - kGlyphHeight * textScale) / 2, label, ink, textScale);
  const int left = x + labelWidth + labelGap;
  for (int i = 0; i < length; ++i) {
    const Rgba c = rampColor((i + 0.5) / length);
    image.fillRect(left + i, y, left + i + 1, y + thickness, c);
  }
  // Outline one pixel outside the colours, so the ends of the ramp keep their full colour.
  image.fillRect(left - 1, y - 1, left + length + 1, y, ink);
  image.fillRect(left - 1, y + thickness, left + length + 1, y + thickness + 1, ink);
  image.fillRect(left - 1, y, left, y + thickness, ink);
  image.fillRect(left + length, y, left + length + 1, y + thickness, ink);
  const double step = roundLength(0.25 * maxValue);
  const int tickTop = y + thickness + 1, textTop = tickTop + tickLength(textScale) + textScale - 1;
  int right = left + length;
  for (int k = 0; k * step <= maxValue * (1.0 + 1e-9); ++k) {
    const int tx = left + static_cast<int>(std::lround(k * step / maxValue * length));
    image.fillRect(tx - textScale / 2, tickTop, tx - textScale / 2 + std::max(1, textScale),
                   tickTop + tickLength(textScale), ink);
    char number[32];
    std::snprintf(number, sizeof number, "%g", k * step);
    const int w = textWidth(number, textScale);
    drawText(image, tx - w / 2, textTop, number, ink, textScale);
    right = std::max(right, tx - w / 2 + w);
  }
  return right - x;
}

}  // namespace surge::render
