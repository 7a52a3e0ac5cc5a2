#include "pressure.h"

namespace surge::detail {

void packVelocityPairs(std::size_t begin, std::size_t end, const float* vx, const float* vy, float* pairs) {
  for (std::size_t i = begin; i < end; ++i) pairs[2 * i] = vx[i], pairs[2 * i + 1] = vy[i];
}

void unpackVelocityPairs(std::size_t begin, std::size_t end, const float* pairs, float* vx, float* vy) {
  for (std::size_t i = begin; i < end; ++i) vx[i] = pairs[2 * i], vy[i] = pairs[2 * i + 1];
}

}  // namespace surge::detail
