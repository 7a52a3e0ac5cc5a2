#include "png_writer.h"

#include <png.h>

#include <cstring>
#include <stdexcept>

namespace surge::render {

void writePng(const std::string& path, const Image& image) {
  // libpng's simplified API: no setjmp/longjmp crossing C++ frames.
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width());
  png.height = static_cast<png_uint_32>(image.height());
  png.format = PNG_FORMAT_RGBA;
  const auto rowStride = static_cast<png_int_32>(image.width() * 4);
  const int ok = png_image_write_to_file(&png, path.c_str(), 0, image.bytes().data(), rowStride, nullptr);
  if (!ok) {
    const std::string message = png.message;
    png_image_free(&png);
    throw std::runtime_error("cannot write PNG '" + path + "': " + message);
  }
}

}  // namespace surge::render
