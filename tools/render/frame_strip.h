#pragma once
/// @file frame_strip.h
/// One picture of a run: its frames as panels in reading order (left to right, then down),
/// each the same world window (by default strip_view.h's) at the same scale, water coloured by speed on
/// one scale and walls grey, its time written above it; an optional title on top, the
/// speed colour scale and a length scale bar underneath.

#include <optional>
#include <string>
#include <vector>

#include "image.h"
#include "particle_picture.h"
#include "snapshot.h"
#include "surge/shapes.h"

namespace surge::render {

/// How to draw a strip of frames.
struct StripOptions {
  int width = 1800;           ///< Image width (pixel), >= 64.
  int marginPixels = 16;      ///< Border of the image (pixel).
  int gapPixels = 12;         ///< Between panels (pixel).
  double targetAspect = 2.0;  ///< The column count makes the image's width:height closest to this.
  double speedTop = 0.0;      ///< Top of the colour scale (m/s); 0: stripSpeedTop of the frames.
  std::optional<Aabb> view;   ///< World window of the panels (metre); default: stripView of the frames.
  std::string title;          ///< Drawn above the panels when not empty (pixel_font.h's characters).
  Rgba background{255, 255, 255, 255};
  Rgba panelBackground{238, 241, 246, 255};
  Rgba ink{40, 40, 40, 255};
  Rgba wallInk{120, 120, 130, 255};
};

/// One frame's panel in the strip.
struct StripPanel {
  int left = 0, top = 0, width = 0, height = 0;  ///< Plot area in the image (pixel).
  PictureFrame frame;                            ///< World (metre) to image pixels.
  double time = 0.0;                             ///< The frame's time (s).
};

/// A drawn strip.
struct FrameStrip {
  Image image;
  std::vector<StripPanel> panels;  ///< One per frame, in the frames' order.
  int columns = 0, rows = 0;
  Aabb view;              ///< World window of every panel (metre).
  double speedTop = 0.0;  ///< Top of the colour scale (m/s).
};

/// Draws `frames` (at least one) of particles of radius `radius` (metre).
/// @throws std::invalid_argument for no frames or invalid options.
FrameStrip drawFrameStrip(const std::vector<ParticleSnapshot>& frames, double radius, const StripOptions& options = {});

}  // namespace surge::render
