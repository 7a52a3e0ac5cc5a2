#include "particle_picture.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>

#include "annotations.h"
#include "pixel_font.h"
#include "png_writer.h"

namespace surge::render {
namespace {

/// Bounding box of the finite particle centres; a unit box at the origin if there are none.
Aabb particleBounds(const ParticleSystem& system) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  Aabb box{{kInf, kInf}, {-kInf, -kInf}};
  const auto xs = system.positionX(), ys = system.positionY();
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) continue;
    box.lower = {std::min(box.lower.x, xs[i]), std::min(box.lower.y, ys[i])};
    box.upper = {std::max(box.upper.x, xs[i]), std::max(box.upper.y, ys[i])};
  }
  if (box.lower.x > box.upper.x) box = {{-0.5f, -0.5f}, {0.5f, 0.5f}};
  return box;
}

void validateOptions(const PictureOptions& o) {
  if (o.width < 32) throw std::invalid_argument("picture width must be at least 32 pixels");
  if (o.marginPixels < 0 || 2 * o.marginPixels >= o.width)
    throw std::invalid_argument("picture margin must be >= 0 and less than half the width");
  if (o.maxHeight < 2 * o.marginPixels + 1) throw std::invalid_argument("picture maxHeight too small for the margin");
}

// Grows `box` to hold the finite outline points.
void includeOutlines(Aabb& box, const std::vector<Outline>& outlines) {
  for (const Outline& outline : outlines)
    for (const Vec2 p : outline.points) {
      if (!isFinite(p)) continue;
      box.lower = {std::min(box.lower.x, p.x), std::min(box.lower.y, p.y)};
      box.upper = {std::max(box.upper.x, p.x), std::max(box.upper.y, p.y)};
    }
}

}  // namespace

Picture drawParticlePicture(const ParticleSystem& system, const PictureOptions& options) {
  validateOptions(options);
  const double radius = system.def().radius;
  Aabb box = particleBounds(system);
  if (system.particleCount() == 0 && !options.outlines.empty()) box = {{1e30f, 1e30f}, {-1e30f, -1e30f}};
  includeOutlines(box, options.outlines);
  if (box.lower.x > box.upper.x) box = {{-0.5f, -0.5f}, {0.5f, 0.5f}};
  const double worldWidth = double(box.upper.x) - box.lower.x + 2.0 * radius;
  const double worldHeight = double(box.upper.y) - box.lower.y + 2.0 * radius;
  const int margin = options.marginPixels;
  const int textScale = std::max(1, options.width / 600);
  const int strip = options.annotate ? kGlyphHeight * textScale + margin : 0;

  // Fit the width; shrink if that makes the image taller than allowed.
  double scale = (options.width - 2 * margin) / worldWidth;
  const int maxPlotHeight = std::max(1, options.maxHeight - 2 * margin - strip);
  if (worldHeight * scale > maxPlotHeight) scale = maxPlotHeight / worldHeight;
  const int plotHeight = std::max(1, static_cast<int>(std::ceil(worldHeight * scale)));
  const int height = plotHeight + 2 * margin + strip;

  PictureFrame frame;
  frame.pixelsPerMetre = scale;
  frame.worldLeft = 0.5 * (double(box.lower.x) + box.upper.x) - 0.5 * options.width / scale;
  frame.worldTop = double(box.upper.y) + radius + margin / scale;

  Picture picture{Image(options.width, height, options.background), frame};
  const auto xs = system.positionX(), ys = system.positionY();
  const auto colors = system.colors();
  const double pixelRadius = radius * scale;
  const bool asleep = system.asleep();
  const auto shade = [&](std::uint8_t own, std::uint8_t grey) {
    return asleep ? static_cast<std::uint8_t>((own + grey + 1) / 2) : own;
  };
  const Rgba grey = options.sleepingShade;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const Color c = colors[i];
    picture.image.fillDisc(frame.toImageX(xs[i]), frame.toImageY(ys[i]), pixelRadius,
                           {shade(c.r, grey.r), shade(c.g, grey.g), shade(c.b, grey.b), 255});
  }
  const double lineWidth = std::max(1.5, 0.25 * pixelRadius);
  for (const Outline& outline : options.outlines) {
    const std::size_t n = outline.points.size();
    for (std::size_t k = 0; k + 1 < n + (outline.closed ? 1 : 0); ++k) {
      const Vec2 a = outline.points[k], b = outline.points[(k + 1) % n];
      picture.image.drawLine(frame.toImageX(a.x), frame.toImageY(a.y), frame.toImageX(b.x), frame.toImageY(b.y),
                             lineWidth, options.outlineInk);
    }
  }
  if (options.annotate) {
    const int top = plotHeight + 2 * margin;
    drawScaleBar(picture.image, margin, top, scale, options.width / 4, options.ink, textScale);
    drawTimeLabel(picture.image, options.width - margin, top, system.time(), options.ink, textScale);
  }
  return picture;
}

PictureFrame writeParticlePicture(const std::string& path, const ParticleSystem& system,
                                  const PictureOptions& options) {
  Picture picture = drawParticlePicture(system, options);
  writePng(path, picture.image);
  return picture.frame;
}

}  // namespace surge::render
