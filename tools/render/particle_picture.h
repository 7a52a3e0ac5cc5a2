#pragma once
/// @file particle_picture.h
/// Pictures of a particle system: every particle a filled disc of the particle radius in
/// its own colour (alpha ignored: drawn opaque) on a light background, the view fitted to
/// the bounding box of all particles with a margin, y up, with a scale bar and the
/// simulated time underneath.

#include <string>
#include <vector>

#include "image.h"
#include "surge/particle_system.h"

namespace surge::render {

/// A polyline in world coordinates (metre), e.g. a body's fixture: drawn over the particles.
struct Outline {
  std::vector<Vec2> points;
  bool closed = false;  ///< Join the last point to the first.
};

/// How to draw a picture.
struct PictureOptions {
  int width = 1200;       ///< Image width (pixel), >= 32.
  int maxHeight = 4800;   ///< Cap on the image height (pixel); tall scenes shrink.
  int marginPixels = 24;  ///< Empty border around the particles (pixel), >= 0.
  Rgba background{255, 255, 255, 255};
  Rgba ink{40, 40, 40, 255};      ///< Scale bar and text.
  bool annotate = true;           ///< Draw the scale bar and time strip at the bottom.
  std::vector<Outline> outlines;  ///< Drawn in `outlineInk`; the view also fits them.
  Rgba outlineInk{200, 60, 40, 255};
  /// A sleeping system's particles (ParticleSystem::asleep) are drawn halfway to this grey,
  /// so frames show when the step skipped them.
  Rgba sleepingShade{150, 150, 165, 255};
};

/// The world-to-image mapping of a picture: world (x, y) in metres to image coordinates in
/// pixels, x to the right, y downwards (pixel (i, j) covers [i, i+1) x [j, j+1)).
struct PictureFrame {
  double worldLeft = 0.0;  ///< World x (metre) at the image's left edge.
  double worldTop = 0.0;   ///< World y (metre) at the image's top edge.
  double pixelsPerMetre = 1.0;

  double toImageX(double x) const { return (x - worldLeft) * pixelsPerMetre; }
  double toImageY(double y) const { return (worldTop - y) * pixelsPerMetre; }
};

/// A drawn picture and its mapping.
struct Picture {
  Image image;
  PictureFrame frame;
};

/// Draws the system's particles as they are now.
/// @throws std::invalid_argument for invalid options.
Picture drawParticlePicture(const ParticleSystem& system, const PictureOptions& options = {});

/// Draws the system (drawParticlePicture) and writes it to `path` as a PNG; returns the frame.
/// @throws std::runtime_error if the file cannot be written.
PictureFrame writeParticlePicture(const std::string& path, const ParticleSystem& system,
                                  const PictureOptions& options = {});

}  // namespace surge::render
