// Legacy VTK PolyData ("# vtk DataFile Version 3.0", binary). Written by hand: the format is
// a few header lines and big-endian arrays, and Debian's libvtk9-dev would bring Java, MPI,
// GDAL and MySQL development packages into the build for it.

#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "particle_dump.h"

namespace surge::dump {
namespace {

std::uint32_t bigEndian(std::uint32_t v) {
  if constexpr (std::endian::native == std::endian::little)
    v = (v >> 24) | ((v >> 8) & 0xFF00u) | ((v << 8) & 0xFF0000u) | (v << 24);
  return v;
}

template <class T>
std::uint32_t bigEndianBits(T value) {
  static_assert(sizeof(T) == 4);
  return bigEndian(std::bit_cast<std::uint32_t>(value));
}

// One binary block: the words, then the newline the format puts after a block.
void writeBlock(std::ofstream& out, const std::vector<std::uint32_t>& words) {
  out.write(reinterpret_cast<const char*>(words.data()), static_cast<std::streamsize>(words.size() * 4));
  out << '\n';
}

template <class T>
void writeScalars(std::ofstream& out, const char* name, const char* type, std::span<const T> values,
                  std::vector<std::uint32_t>& words) {
  out << "SCALARS " << name << ' ' << type << " 1\nLOOKUP_TABLE default\n";
  words.clear();
  for (const T v : values) words.push_back(bigEndianBits(v));
  writeBlock(out, words);
}

}  // namespace

void writeVtkFrame(const std::string& path, const ParticleSystem& p, const std::string& title) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  const std::size_t n = p.particleCount();
  // The title is one line of at most 256 characters.
  std::string line = title.substr(0, 255);
  for (char& c : line) c = c == '\n' || c == '\r' ? ' ' : c;
  out << "# vtk DataFile Version 3.0\n" << line << "\nBINARY\nDATASET POLYDATA\n";
  std::vector<std::uint32_t> words;
  words.reserve(3 * n);
  out << "POINTS " << n << " float\n";
  for (std::size_t i = 0; i < n; ++i) {
    words.push_back(bigEndianBits(p.positionX()[i]));
    words.push_back(bigEndianBits(p.positionY()[i]));
    words.push_back(bigEndianBits(0.0f));
  }
  writeBlock(out, words);
  // One vertex cell per particle: "1 i".
  out << "VERTICES " << n << ' ' << 2 * n << '\n';
  words.clear();
  for (std::size_t i = 0; i < n; ++i) {
    words.push_back(bigEndian(1u));
    words.push_back(bigEndian(static_cast<std::uint32_t>(i)));
  }
  writeBlock(out, words);
  out << "POINT_DATA " << n << "\nVECTORS velocity float\n";
  words.clear();
  for (std::size_t i = 0; i < n; ++i) {
    words.push_back(bigEndianBits(p.velocityX()[i]));
    words.push_back(bigEndianBits(p.velocityY()[i]));
    words.push_back(bigEndianBits(0.0f));
  }
  writeBlock(out, words);
  writeScalars(out, "weight", "float", p.weights(), words);
  writeScalars(out, "flags", "unsigned_int", p.flags(), words);
  writeScalars(out, "group", "int", p.groupSlots(), words);
  out.close();
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace surge::dump
