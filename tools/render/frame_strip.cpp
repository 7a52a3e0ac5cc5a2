#include "frame_strip.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "annotations.h"
#include "color_ramp.h"
#include "pixel_font.h"
#include "strip_view.h"

namespace surge::render {
namespace {

/// Pixel sizes of a strip with a given column count.
struct Layout {
  int columns = 1, rows = 1;
  int panelWidth = 1, panelHeight = 1;
  int textScale = 1;
  int titleHeight = 0, captionHeight = 0, footerHeight = 0;
  int height = 0;
};

constexpr int kColorBarThicknessGlyphs = 1;  // In glyph heights.

Layout layoutFor(int columns, int panels, double viewAspect, const StripOptions& o, bool hasTitle) {
  Layout l;
  l.columns = columns;
  l.rows = (panels + columns - 1) / columns;
  l.textScale = std::max(1, o.width / 600);
  const int text = kGlyphHeight * l.textScale;
  l.panelWidth = std::max(1, (o.width - 2 * o.marginPixels - (columns - 1) * o.gapPixels) / columns);
  l.panelHeight = std::max(1, static_cast<int>(std::lround(l.panelWidth / viewAspect)));
  l.titleHeight = hasTitle ? text + 2 * o.gapPixels : 0;
  l.captionHeight = text + 2 * l.textScale + 2;
  l.footerHeight = o.gapPixels + colorBarHeight(kColorBarThicknessGlyphs * text, l.textScale);
  l.height = 2 * o.marginPixels + l.titleHeight + l.rows * (l.captionHeight + l.panelHeight) +
             (l.rows - 1) * o.gapPixels + l.footerHeight;
  return l;
}

// Only the fewest columns for each row count: the last row is then never emptier than needed.
Layout chooseLayout(int panels, double viewAspect, const StripOptions& o, bool hasTitle) {
  Layout best = layoutFor(panels, panels, viewAspect, o, hasTitle);
  auto misfit = [&](const Layout& l) { return std::abs(std::log(double(o.width) / l.height / o.targetAspect)); };
  for (int rows = 2; rows <= panels; ++rows) {
    const Layout l = layoutFor((panels + rows - 1) / rows, panels, viewAspect, o, hasTitle);
    if (misfit(l) < misfit(best)) best = l;
  }
  return best;
}

Image drawPanel(const ParticleSnapshot& f, const Layout& l, const Aabb& view, double radius, double speedTop,
                const StripOptions& o) {
  Image panel(l.panelWidth, l.panelHeight, o.panelBackground);
  const double scale = l.panelWidth / (double(view.upper.x) - view.lower.x);
  // 10 % larger than the particle: water at rest sits on a lattice of pitch 1.5 radii whose
  // diagonal gaps (1.06 radii from each centre) would otherwise show as a moire of dots.
  const double pixelRadius = 1.1 * radius * scale;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Rgba c = f.wall[i] ? o.wallInk : rampColor(std::hypot(double(f.vx[i]), double(f.vy[i])) / speedTop);
    panel.fillDisc((f.x[i] - view.lower.x) * scale, (view.upper.y - f.y[i]) * scale, pixelRadius, c);
  }
  return panel;
}

void validate(const std::vector<ParticleSnapshot>& frames, const StripOptions& o) {
  if (frames.empty()) throw std::invalid_argument("a strip needs at least one frame");
  if (o.width < 64) throw std::invalid_argument("strip width must be at least 64 pixels");
  if (o.marginPixels < 0 || o.gapPixels < 0 || 4 * o.marginPixels >= o.width)
    throw std::invalid_argument("strip margin and gap must be >= 0, the margin under a quarter of the width");
  if (!(o.targetAspect > 0.0) || !(o.speedTop >= 0.0)) throw std::invalid_argument("strip aspect and speed scale");
  if (o.view && !(o.view->upper.x > o.view->lower.x && o.view->upper.y > o.view->lower.y))
    throw std::invalid_argument("strip view must have a positive width and height");
}

}  // namespace

FrameStrip drawFrameStrip(const std::vector<ParticleSnapshot>& frames, double radius, const StripOptions& o) {
  validate(frames, o);
  const Aabb view = o.view ? *o.view : stripView(frames, radius);
  const double viewAspect = (double(view.upper.x) - view.lower.x) / (double(view.upper.y) - view.lower.y);
  const Layout l = chooseLayout(static_cast<int>(frames.size()), viewAspect, o, !o.title.empty());
  const double speedTop = o.speedTop > 0.0 ? o.speedTop : stripSpeedTop(frames);
  FrameStrip strip{Image(o.width, l.height, o.background), {}, l.columns, l.rows, view, speedTop};
  const int text = kGlyphHeight * l.textScale;
  const double scale = l.panelWidth / (double(view.upper.x) - view.lower.x);

  if (!o.title.empty()) drawText(strip.image, o.marginPixels, o.marginPixels, o.title, o.ink, l.textScale);
  const int panelsTop = o.marginPixels + l.titleHeight;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const int column = static_cast<int>(k) % l.columns, row = static_cast<int>(k) / l.columns;
    StripPanel p;
    p.left = o.marginPixels + column * (l.panelWidth + o.gapPixels);
    p.top = panelsTop + row * (l.captionHeight + l.panelHeight + o.gapPixels) + l.captionHeight;
    p.width = l.panelWidth;
    p.height = l.panelHeight;
    p.frame.pixelsPerMetre = scale;
    p.frame.worldLeft = view.lower.x - p.left / scale;
    p.frame.worldTop = view.upper.y + p.top / scale;
    p.time = frames[k].time;
    strip.image.paste(drawPanel(frames[k], l, view, radius, speedTop, o), p.left, p.top);
    drawText(strip.image, p.left, p.top - l.captionHeight + 1, timeText(p.time), o.ink, l.textScale);
    strip.panels.push_back(p);
  }

  const int footerTop = l.height - o.marginPixels - l.footerHeight + o.gapPixels;
  const int barWidth = drawColorBar(strip.image, o.marginPixels, footerTop, o.width / 4,
                                    kColorBarThicknessGlyphs * text, speedTop, "speed m/s", o.ink, l.textScale);
  drawScaleBar(strip.image, o.marginPixels + barWidth + 6 * kGlyphAdvance * l.textScale, footerTop, scale, o.width / 5,
               o.ink, l.textScale);
  return strip;
}

}  // namespace surge::render
