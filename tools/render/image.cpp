#include "image.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace surge::render {

Image::Image(int width, int height, Rgba fill) : width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("image size must be positive");
  bytes_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  for (std::size_t i = 0; i < bytes_.size(); i += 4) {
    bytes_[i] = fill.r;
    bytes_[i + 1] = fill.g;
    bytes_[i + 2] = fill.b;
    bytes_[i + 3] = fill.a;
  }
}

Rgba Image::at(int x, int y) const {
  const std::size_t i =
      (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)) * 4;
  return {bytes_[i], bytes_[i + 1], bytes_[i + 2], bytes_[i + 3]};
}

void Image::set(int x, int y, Rgba c) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const std::size_t i =
      (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)) * 4;
  bytes_[i] = c.r;
  bytes_[i + 1] = c.g;
  bytes_[i + 2] = c.b;
  bytes_[i + 3] = c.a;
}

void Image::fillRect(int x0, int y0, int x1, int y1, Rgba c) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, width_);
  y1 = std::min(y1, height_);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) set(x, y, c);
}

void Image::fillDisc(double cx, double cy, double radius, Rgba c) {
  if (!std::isfinite(cx) || !std::isfinite(cy) || !(radius >= 0.0)) return;
  // Reject far-away centres before converting to int (escaped particles can be anywhere).
  if (cx < -radius - 1.0 || cy < -radius - 1.0 || cx > width_ + radius + 1.0 || cy > height_ + radius + 1.0) return;
  const int x0 = static_cast<int>(std::floor(cx - radius)), x1 = static_cast<int>(std::ceil(cx + radius));
  const int y0 = static_cast<int>(std::floor(cy - radius)), y1 = static_cast<int>(std::ceil(cy + radius));
  const double r2 = radius * radius;
  for (int y = std::max(y0, 0); y <= std::min(y1, height_ - 1); ++y) {
    const double dy = y + 0.5 - cy;
    for (int x = std::max(x0, 0); x <= std::min(x1, width_ - 1); ++x) {
      const double dx = x + 0.5 - cx;
      if (dx * dx + dy * dy <= r2) set(x, y, c);
    }
  }
  set(static_cast<int>(std::floor(cx)), static_cast<int>(std::floor(cy)), c);
}

void Image::drawLine(double x0, double y0, double x1, double y1, double thickness, Rgba c) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  // Clip to a box around the image first, so a segment far outside costs nothing.
  const double pad = thickness + 1.0;
  if (std::max(x0, x1) < -pad || std::max(y0, y1) < -pad || std::min(x0, x1) > width_ + pad ||
      std::min(y0, y1) > height_ + pad)
    return;
  // Discs every half pixel along the segment: simple and gap-free at any slope.
  const double length = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::min(1 << 20, static_cast<int>(std::ceil(2.0 * length)) + 1);
  for (int k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    fillDisc(x0 + t * (x1 - x0), y0 + t * (y1 - y0), 0.5 * thickness, c);
  }
}

void Image::paste(const Image& source, int x, int y) {
  const int y0 = std::max(0, -y), y1 = std::min(source.height(), height_ - y);
  const int x0 = std::max(0, -x), x1 = std::min(source.width(), width_ - x);
  if (x0 >= x1) return;
  const auto rowBytes = static_cast<std::size_t>(x1 - x0) * 4;
  for (int row = y0; row < y1; ++row) {
    const std::size_t from = (static_cast<std::size_t>(row) * source.width() + x0) * 4;
    const std::size_t to = (static_cast<std::size_t>(row + y) * width_ + (x0 + x)) * 4;
    std::copy_n(source.bytes_.begin() + static_cast<std::ptrdiff_t>(from), rowBytes,
                bytes_.begin() + static_cast<std::ptrdiff_t>(to));
  }
}

}  // namespace surge::render
