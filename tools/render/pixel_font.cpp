#include "pixel_font.h"

#include <array>
#include <cstdint>

namespace surge::render {
namespace {

/// One glyph: 7 rows, top first; bit 4 of a row is the leftmost pixel.
using Glyph = std::array<std::uint8_t, kGlyphHeight>;

constexpr std::array<Glyph, 10> kDigits = {{
    {0b01110, 0b10001, 0b10011, 0b10101, 0b11001, 0b10001, 0b01110},  // 0
    {0b00100, 0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110},  // 1
    {0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0b01000, 0b11111},  // 2
    {0b11111, 0b00010, 0b00100, 0b00010, 0b00001, 0b10001, 0b01110},  // 3
    {0b00010, 0b00110, 0b01010, 0b10010, 0b11111, 0b00010, 0b00010},  // 4
    {0b11111, 0b10000, 0b11110, 0b00001, 0b00001, 0b10001, 0b01110},  // 5
    {0b00110, 0b01000, 0b10000, 0b11110, 0b10001, 0b10001, 0b01110},  // 6
    {0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b01000, 0b01000},  // 7
    {0b01110, 0b10001, 0b10001, 0b01110, 0b10001, 0b10001, 0b01110},  // 8
    {0b01110, 0b10001, 0b10001, 0b01111, 0b00001, 0b00010, 0b01100},  // 9
}};

constexpr Glyph kDot = {0, 0, 0, 0, 0, 0b01100, 0b01100};
constexpr Glyph kMinus = {0, 0, 0, 0b11111, 0, 0, 0};
constexpr Glyph kEquals = {0, 0, 0b11111, 0, 0b11111, 0, 0};
constexpr Glyph kS = {0, 0, 0b01111, 0b10000, 0b01110, 0b00001, 0b11110};
constexpr Glyph kM = {0, 0, 0b11010, 0b10101, 0b10101, 0b10001, 0b10001};
constexpr Glyph kT = {0b01000, 0b01000, 0b11100, 0b01000, 0b01000, 0b01001, 0b00110};
constexpr Glyph kSpace = {0, 0, 0, 0, 0, 0, 0};
constexpr Glyph kUnknown = {0b11111, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b11111};

const Glyph& glyphFor(char c) {
  if (c >= '0' && c <= '9') return kDigits[static_cast<std::size_t>(c - '0')];
  switch (c) {
    case '.':
      return kDot;
    case '-':
      return kMinus;
    case '=':
      return kEquals;
    case 's':
      return kS;
    case 'm':
      return kM;
    case 't':
      return kT;
    case ' ':
      return kSpace;
    default:
      return kUnknown;
  }
}

}  // namespace

int textWidth(std::string_view text, int scale) {
  if (text.empty()) return 0;
  return (static_cast<int>(text.size()) * kGlyphAdvance - (kGlyphAdvance - kGlyphWidth)) * scale;
}

void drawText(Image& image, int x, int y, std::string_view text, Rgba ink, int scale) {
  for (char c : text) {
    const Glyph& glyph = glyphFor(c);
    for (int row = 0; row < kGlyphHeight; ++row)
      for (int col = 0; col < kGlyphWidth; ++col)
        if (glyph[static_cast<std::size_t>(row)] & (1u << (kGlyphWidth - 1 - col)))
          image.fillRect(x + col * scale, y + row * scale, x + (col + 1) * scale, y + (row + 1) * scale, ink);
    x += kGlyphAdvance * scale;
  }
}

}  // namespace surge::render
