#include "annotations.h"

#include <cmath>
#include <cstdio>
#include <string>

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

void drawTimeLabel(Image& image, int right, int y, double seconds, Rgba ink, int textScale) {
  char label[48];
  std::snprintf(label, sizeof label, "t = %.2f s", seconds);
  drawText(image, right - textWidth(label, textScale), y, label, ink, textScale);
}

}  // namespace surge::render
