#pragma once
/// @file png_writer.h
/// Writes an Image as an 8-bit RGBA PNG file (libpng).

#include <string>

#include "image.h"

namespace surge::render {

/// Writes `image` to `path` as an 8-bit RGBA PNG, replacing any existing file.
/// @throws std::runtime_error naming the path and libpng's message on failure.
void writePng(const std::string& path, const Image& image);

}  // namespace surge::render
