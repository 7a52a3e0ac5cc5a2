#include "query_index.h"

#include "kernels/kernel_table.h"
#include "system_state.h"

namespace surge::detail {

const QueryIndex& queryIndex(SystemState& s) {
  QueryIndex& q = s.queryIndex;
  const std::lock_guard<std::mutex> lock(q.building);
  if (q.builtAt == s.positionsVersion) return q;
  const ParticleStore& p = s.particles;
  q.count = p.size();
  const float diameter = 2.0f * s.def.radius;
  q.grid = computeCellGrid(p.positionX.span(), p.positionY.span(), diameter);
  s.executor.run([&] {
    const bool sorted = computeCellKeys(*s.kernels, q.grid, p.positionX.span(), p.positionY.span(), q.keys);
    if (sorted || q.count == 0) return;
    const std::span order(q.keys.order.data(), q.count);
    if (q.grid.narrowKeys) {
      s.sorter.sort(std::span(q.keys.narrow.data(), q.count), order, q.grid.keyBits);
    } else {
      s.sorter.sort(std::span(q.keys.wide.data(), q.count), order, q.grid.keyBits);
    }
  });
  q.builtAt = s.positionsVersion;
  return q;
}

}  // namespace surge::detail
