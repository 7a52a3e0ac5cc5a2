// NumPy frames through xtensor's .npy writer (Debian's libxtensor-dev).

#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>

#include <xtensor/xadapt.hpp>
#include <xtensor/xnpy.hpp>
#include <xtensor/xtensor.hpp>

#include "particle_dump.h"

namespace surge::dump {
namespace {

// xtensor's string form of the file, written here so that a failed write is an error.
void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

template <class T>
void writeColumn(const std::string& path, std::span<const T> values) {
  const std::array<std::size_t, 1> shape{values.size()};
  writeFile(path, xt::dump_npy(xt::adapt(values.data(), values.size(), xt::no_ownership(), shape)));
}

void writePairs(const std::string& path, std::span<const float> x, std::span<const float> y) {
  xt::xtensor<float, 2> pairs = xt::empty<float>({x.size(), std::size_t{2}});
  for (std::size_t i = 0; i < x.size(); ++i) pairs(i, 0) = x[i], pairs(i, 1) = y[i];
  writeFile(path, xt::dump_npy(pairs));
}

}  // namespace

void writeNpyFrame(const std::string& prefix, const ParticleSystem& p) {
  writePairs(prefix + "_position.npy", p.positionX(), p.positionY());
  writePairs(prefix + "_velocity.npy", p.velocityX(), p.velocityY());
  writeColumn(prefix + "_flags.npy", p.flags());
  writeColumn(prefix + "_weight.npy", p.weights());
  writeColumn(prefix + "_group.npy", p.groupSlots());
}

}  // namespace surge::dump
