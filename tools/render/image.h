#pragma once
/// @file image.h
/// A plain 8-bit RGBA raster with the few drawing primitives the pictures need.
/// Row 0 is the top row; coordinates are pixels, x to the right, y downwards.

#include <cstdint>
#include <vector>

namespace surge::render {

/// An 8-bit-per-channel colour with alpha (255 = opaque).
struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(Rgba, Rgba) = default;
};

/// A width x height RGBA image, rows top to bottom, 4 bytes per pixel.
class Image {
 public:
  /// An image filled with `fill`; width and height must be > 0.
  Image(int width, int height, Rgba fill);

  int width() const { return width_; }
  int height() const { return height_; }
  /// The pixel bytes, row-major from the top row, RGBA order.
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

  /// The colour at (x, y); (x, y) must be inside.
  Rgba at(int x, int y) const;
  /// Sets (x, y) to `c` (opaque write, alpha stored as given); pixels outside are ignored.
  void set(int x, int y, Rgba c);
  /// Fills the rectangle [x0, x1) x [y0, y1), clipped to the image.
  void fillRect(int x0, int y0, int x1, int y1, Rgba c);
  /// Fills every pixel whose centre lies within `radius` pixels of (cx, cy) (pixel units,
  /// where pixel (x, y) has its centre at (x + 0.5, y + 0.5)). The pixel holding the centre
  /// is always set, so a disc smaller than a pixel stays visible.
  void fillDisc(double cx, double cy, double radius, Rgba c);
  /// Draws a line `thickness` pixels wide from (x0, y0) to (x1, y1) (pixel units as above),
  /// clipped to the image; non-finite ends draw nothing.
  void drawLine(double x0, double y0, double x1, double y1, double thickness, Rgba c);
  /// Copies `source` with its top-left pixel at (x, y), clipped to this image.
  void paste(const Image& source, int x, int y);

 private:
  int width_;
  int height_;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace surge::render
