#include "pixel_font.h"

#include <array>
#include <cstdint>

namespace surge::render {
namespace {

/// One glyph: the 7 rows of the cell then the descender's rows, top first; bit 4 of a row
/// is the leftmost pixel. Unlisted rows are 0.
using Glyph = std::array<std::uint8_t, kGlyphHeight + kGlyphDescent>;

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

// Lower case: x-height rows 2-6, ascenders from row 0, descenders in rows 7-8.
constexpr std::array<Glyph, 26> kLower = {{
    {0, 0, 0b01110, 0b00001, 0b01111, 0b10001, 0b01111},                          // a
    {0b10000, 0b10000, 0b10110, 0b11001, 0b10001, 0b10001, 0b11110},              // b
    {0, 0, 0b01110, 0b10000, 0b10000, 0b10001, 0b01110},                          // c
    {0b00001, 0b00001, 0b01101, 0b10011, 0b10001, 0b10001, 0b01111},              // d
    {0, 0, 0b01110, 0b10001, 0b11111, 0b10000, 0b01110},                          // e
    {0b00110, 0b01001, 0b01000, 0b11100, 0b01000, 0b01000, 0b01000},              // f
    {0, 0, 0b01111, 0b10001, 0b10001, 0b10011, 0b01101, 0b00001, 0b01110},        // g
    {0b10000, 0b10000, 0b10110, 0b11001, 0b10001, 0b10001, 0b10001},              // h
    {0b00100, 0, 0b01100, 0b00100, 0b00100, 0b00100, 0b01110},                    // i
    {0b00010, 0, 0b00110, 0b00010, 0b00010, 0b00010, 0b00010, 0b10010, 0b01100},  // j
    {0b10000, 0b10000, 0b10010, 0b10100, 0b11000, 0b10100, 0b10010},              // k
    {0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110},              // l
    {0, 0, 0b11010, 0b10101, 0b10101, 0b10001, 0b10001},                          // m
    {0, 0, 0b10110, 0b11001, 0b10001, 0b10001, 0b10001},                          // n
    {0, 0, 0b01110, 0b10001, 0b10001, 0b10001, 0b01110},                          // o
    {0, 0, 0b10110, 0b11001, 0b10001, 0b11001, 0b10110, 0b10000, 0b10000},        // p
    {0, 0, 0b01101, 0b10011, 0b10001, 0b10011, 0b01101, 0b00001, 0b00001},        // q
    {0, 0, 0b10110, 0b11001, 0b10000, 0b10000, 0b10000},                          // r
    {0, 0, 0b01111, 0b10000, 0b01110, 0b00001, 0b11110},                          // s
    {0b01000, 0b01000, 0b11100, 0b01000, 0b01000, 0b01001, 0b00110},              // t
    {0, 0, 0b10001, 0b10001, 0b10001, 0b10011, 0b01101},                          // u
    {0, 0, 0b10001, 0b10001, 0b10001, 0b01010, 0b00100},                          // v
    {0, 0, 0b10001, 0b10001, 0b10101, 0b10101, 0b01010},                          // w
    {0, 0, 0b10001, 0b01010, 0b00100, 0b01010, 0b10001},                          // x
    {0, 0, 0b10001, 0b10001, 0b10001, 0b10011, 0b01101, 0b00001, 0b01110},        // y
    {0, 0, 0b11111, 0b00010, 0b00100, 0b01000, 0b11111},                          // z
}};

constexpr Glyph kDot = {0, 0, 0, 0, 0, 0b01100, 0b01100};
constexpr Glyph kComma = {0, 0, 0, 0, 0, 0b01100, 0b00100, 0b01000};
constexpr Glyph kColon = {0, 0b01100, 0b01100, 0, 0b01100, 0b01100, 0};
constexpr Glyph kMinus = {0, 0, 0, 0b11111, 0, 0, 0};
constexpr Glyph kPlus = {0, 0b00100, 0b00100, 0b11111, 0b00100, 0b00100, 0};
constexpr Glyph kEquals = {0, 0, 0b11111, 0, 0b11111, 0, 0};
constexpr Glyph kSlash = {0b00001, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0b10000};
constexpr Glyph kOpen = {0b00010, 0b00100, 0b01000, 0b01000, 0b01000, 0b00100, 0b00010};
constexpr Glyph kClose = {0b01000, 0b00100, 0b00010, 0b00010, 0b00010, 0b00100, 0b01000};
constexpr Glyph kSpace = {0, 0, 0, 0, 0, 0, 0};
constexpr Glyph kUnknown = {0b11111, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b11111};

const Glyph& glyphFor(char c) {
  if (c >= '0' && c <= '9') return kDigits[static_cast<std::size_t>(c - '0')];
  if (c >= 'a' && c <= 'z') return kLower[static_cast<std::size_t>(c - 'a')];
  switch (c) {
    case '.':
      return kDot;
    case ',':
      return kComma;
    case ':':
      return kColon;
    case '-':
      return kMinus;
    case '+':
      return kPlus;
    case '=':
      return kEquals;
    case '/':
      return kSlash;
    case '(':
      return kOpen;
    case ')':
      return kClose;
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
    for (int row = 0; row < kGlyphHeight + kGlyphDescent; ++row)
      for (int col = 0; col < kGlyphWidth; ++col)
        if (glyph[static_cast<std::size_t>(row)] & (1u << (kGlyphWidth - 1 - col)))
          image.fillRect(x + col * scale, y + row * scale, x + (col + 1) * scale, y + (row + 1) * scale, ink);
    x += kGlyphAdvance * scale;
  }
}

}  // namespace surge::render
