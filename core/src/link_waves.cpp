#include "link_waves.h"

#include <algorithm>

namespace surge::detail {

void buildLinkWaves(std::span<const std::span<const std::uint32_t>> columns, std::size_t particleCount,
                    LinkWaves& waves) {
  const std::size_t n = columns.empty() ? 0 : columns[0].size();
  waves.waveOf.resize(n);
  waves.order.resize(n);
  waves.lastWave.resize(particleCount);
  std::fill(waves.lastWave.begin(), waves.lastWave.end(), 0u);  // Wave + 1 of a particle's last link; 0: none.
  std::uint32_t waveCount = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t wave = 0;
    for (const auto& column : columns) wave = std::max(wave, waves.lastWave[column[i]]);
    for (const auto& column : columns) waves.lastWave[column[i]] = wave + 1;
    waves.waveOf[i] = wave;
    waveCount = std::max(waveCount, wave + 1);
  }
  // Counting sort by wave, stable.
  waves.ends.assign(waveCount, 0u);
  for (std::size_t i = 0; i < n; ++i) ++waves.ends[waves.waveOf[i]];
  std::uint32_t end = 0;
  for (std::uint32_t& e : waves.ends) end += e, e = end;
  for (std::size_t i = n; i-- > 0;) waves.order[--waves.ends[waves.waveOf[i]]] = static_cast<std::uint32_t>(i);
  for (std::uint32_t w = 0; w < waveCount; ++w) waves.ends[w] = w + 1 < waveCount ? waves.ends[w + 1] : static_cast<std::uint32_t>(n);
}

}  // namespace surge::detail
