#include "pairs_triads.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include "surge/parallel/parallel_for.h"
#include "surge/particle_flags.h"
#include "triangulation.h"

namespace surge::detail {

void ParticlePairs::clear() {
  a.clear();
  b.clear();
  flags.clear();
  strength.clear();
  restLength.clear();
}

void ParticleTriads::clear() {
  a.clear();
  b.clear();
  c.clear();
  flags.clear();
  strength.clear();
  restAX.clear();
  restAY.clear();
  restBX.clear();
  restBY.clear();
  restCX.clear();
  restCY.clear();
}

namespace {

// Cell coordinates are clamped so far or non-finite positions stay representable; they then
// share border cells, which is still correct since every candidate's distance is tested.
constexpr float kMaxCell = 1073741824.0f;  // 2^30

std::int32_t cellCoordinate(float v, float inverseCell) {
  float c = std::floor(v * inverseCell);
  if (!(c > -kMaxCell)) c = -kMaxCell;  // Also NaN.
  if (!(c < kMaxCell)) c = kMaxCell;
  return static_cast<std::int32_t>(c);
}

// Row-major cell key; a row's cells are consecutive keys, so the three cells of the next row
// around a column are one key range (columns stay within +-2^30, far from wrapping).
std::uint64_t cellKey(std::int32_t column, std::int32_t row) {
  const auto r = static_cast<std::uint64_t>(static_cast<std::int64_t>(row) + 0x80000000ll);
  const auto c = static_cast<std::uint64_t>(static_cast<std::int64_t>(column) + 0x80000000ll);
  return (r << 32) | c;
}

struct CellEntry {
  std::uint64_t key;
  std::uint32_t index;
  std::int32_t column, row;
};

struct PairCandidate {
  std::uint64_t ab;  // a << 32 | b, a < b
  float restLength;
};

}  // namespace

bool appendPairs(const float* x, const float* y, const std::uint32_t* flags, GroupRange range, float diameter,
                 std::uint32_t pairFlags, ParticlePairs& out, std::uint32_t maxPairsPerParticle) {
  if (range.count < 2 || !(diameter > 0.0f) || !std::isfinite(diameter)) return true;
  bool anyPairFlag = false;
  for (std::uint32_t i = range.first; i < range.first + range.count && !anyPairFlag; ++i) {
    anyPairFlag = (flags[i] & pairFlags) != 0;
  }
  if (!anyPairFlag) return true;

  const float inverseCell = 1.0f / diameter;
  const float diameterSquared = diameter * diameter;
  std::vector<CellEntry> cells(range.count);
  for (std::uint32_t k = 0; k < range.count; ++k) {
    const std::uint32_t i = range.first + k;
    const std::int32_t column = cellCoordinate(x[i], inverseCell), row = cellCoordinate(y[i], inverseCell);
    cells[k] = {cellKey(column, row), i, column, row};
  }
  std::sort(cells.begin(), cells.end(),
            [](const CellEntry& l, const CellEntry& r) { return l.key != r.key ? l.key < r.key : l.index < r.index; });

  std::vector<PairCandidate> candidates;
  const bool bounded = maxPairsPerParticle != kUnboundedPairs;
  std::vector<std::uint32_t> pairsOf(bounded ? range.count : 0);
  bool overBound = false;
  auto test = [&](std::uint32_t i, std::uint32_t j) {
    const std::uint32_t a = std::min(i, j), b = std::max(i, j);
    if (((flags[a] | flags[b]) & pairFlags) == 0) return;
    const float dx = x[b] - x[a], dy = y[b] - y[a];
    const float d2 = dx * dx + dy * dy;
    if (d2 < diameterSquared) {
      candidates.push_back({(std::uint64_t{a} << 32) | b, std::sqrt(d2)});
      if (bounded && (++pairsOf[a - range.first] > maxPairsPerParticle || ++pairsOf[b - range.first] > maxPairsPerParticle))
        overBound = true;
    }
  };
  auto firstWithKey = [&](std::uint64_t key) {
    return static_cast<std::size_t>(
        std::lower_bound(cells.begin(), cells.end(), key, [](const CellEntry& e, std::uint64_t k) { return e.key < k; }) -
        cells.begin());
  };

  for (std::size_t s = 0; s < cells.size() && !overBound;) {
    std::size_t e = s + 1;
    while (e < cells.size() && cells[e].key == cells[s].key) ++e;
    const std::int32_t column = cells[s].column, row = cells[s].row;
    // Half the 3x3 stencil: this cell, its right neighbour, and the three cells of the next row.
    // The loops stop at the first particle over the bound, so a pile costs O(n * bound).
    for (std::size_t i = s; i < e && !overBound; ++i) {
      for (std::size_t j = i + 1; j < e && !overBound; ++j) test(cells[i].index, cells[j].index);
    }
    const std::size_t rightBegin = e, rightEnd = firstWithKey(cells[s].key + 2);
    std::size_t aboveBegin = rightEnd, aboveEnd = rightEnd;
    if (row < static_cast<std::int32_t>(kMaxCell)) {
      aboveBegin = firstWithKey(cellKey(column - 1, row + 1));
      aboveEnd = firstWithKey(cellKey(column + 1, row + 1) + 1);
    }
    for (std::size_t i = s; i < e && !overBound; ++i) {
      for (std::size_t j = rightBegin; j < rightEnd && !overBound; ++j) test(cells[i].index, cells[j].index);
      for (std::size_t j = aboveBegin; j < aboveEnd && !overBound; ++j) test(cells[i].index, cells[j].index);
    }
    s = e;
  }
  if (overBound) return false;

  std::sort(candidates.begin(), candidates.end(),
            [](const PairCandidate& l, const PairCandidate& r) { return l.ab < r.ab; });
  const std::size_t base = out.size(), total = base + candidates.size();
  out.a.resize(total);
  out.b.resize(total);
  out.flags.resize(total);
  out.strength.resize(total);
  out.restLength.resize(total);
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const auto a = static_cast<std::uint32_t>(candidates[k].ab >> 32);
    const auto b = static_cast<std::uint32_t>(candidates[k].ab);
    out.a[base + k] = a;
    out.b[base + k] = b;
    out.flags[base + k] = flags[a] | flags[b];
    out.strength[base + k] = range.strength;
    out.restLength[base + k] = candidates[k].restLength;
  }
  return true;
}

void appendElasticTriads(const float* x, const float* y, const std::uint32_t* flags, GroupRange range,
                         float maxTriadDistance, ParticleTriads& out) {
  if (range.count < 3 || !(maxTriadDistance > 0.0f)) return;
  bool anyElastic = false;
  for (std::uint32_t i = range.first; i < range.first + range.count && !anyElastic; ++i) {
    anyElastic = (flags[i] & kElasticParticle) != 0;
  }
  if (!anyElastic) return;

  const auto triangles =
      delaunayTriangles(std::span<const float>(x + range.first, range.count), std::span<const float>(y + range.first, range.count));
  const float maxSquared = maxTriadDistance * maxTriadDistance;
  auto shortEdge = [&](std::uint32_t i, std::uint32_t j) {
    const float dx = x[j] - x[i], dy = y[j] - y[i];
    return dx * dx + dy * dy < maxSquared;
  };
  auto tooFlat = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const double abx = static_cast<double>(x[b]) - x[a], aby = static_cast<double>(y[b]) - y[a];
    const double bcx = static_cast<double>(x[c]) - x[b], bcy = static_cast<double>(y[c]) - y[b];
    const double cax = static_cast<double>(x[a]) - x[c], cay = static_cast<double>(y[a]) - y[c];
    const double area2 = abx * (-cay) - aby * (-cax);  // cross(b - a, c - a), positive (CCW).
    const double longest = std::max({abx * abx + aby * aby, bcx * bcx + bcy * bcy, cax * cax + cay * cay});
    return !(area2 >= kMinTriadHeightRatio * longest);
  };
  for (const auto& t : triangles) {
    const std::uint32_t a = range.first + t[0], b = range.first + t[1], c = range.first + t[2];
    const std::uint32_t united = flags[a] | flags[b] | flags[c];
    if ((united & kElasticParticle) == 0) continue;
    if (!shortEdge(a, b) || !shortEdge(b, c) || !shortEdge(c, a)) continue;
    if (tooFlat(a, b, c)) continue;
    // Centroid in double so the three offsets sum to (nearly) zero in float.
    const double cx = (static_cast<double>(x[a]) + x[b] + x[c]) / 3.0;
    const double cy = (static_cast<double>(y[a]) + y[b] + y[c]) / 3.0;
    out.a.push_back(a);
    out.b.push_back(b);
    out.c.push_back(c);
    out.flags.push_back(united);
    out.strength.push_back(range.strength);
    out.restAX.push_back(static_cast<float>(x[a] - cx));
    out.restAY.push_back(static_cast<float>(y[a] - cy));
    out.restBX.push_back(static_cast<float>(x[b] - cx));
    out.restBY.push_back(static_cast<float>(y[b] - cy));
    out.restCX.push_back(static_cast<float>(x[c] - cx));
    out.restCY.push_back(static_cast<float>(y[c] - cy));
  }
}

namespace {

// New index of `old`, or kRemovedIndex (also for an index outside the table).
std::uint32_t mapped(std::span<const std::uint32_t> newIndexOfOld, std::uint32_t old) {
  return old < newIndexOfOld.size() ? newIndexOfOld[old] : kRemovedIndex;
}

}  // namespace

void remapPairs(ParticlePairs& pairs, std::span<const std::uint32_t> newIndexOfOld) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const std::uint32_t a = mapped(newIndexOfOld, pairs.a[i]), b = mapped(newIndexOfOld, pairs.b[i]);
    if (a == kRemovedIndex || b == kRemovedIndex) continue;
    pairs.a[kept] = a;
    pairs.b[kept] = b;
    pairs.flags[kept] = pairs.flags[i];
    pairs.strength[kept] = pairs.strength[i];
    pairs.restLength[kept] = pairs.restLength[i];
    ++kept;
  }
  pairs.a.resize(kept);
  pairs.b.resize(kept);
  pairs.flags.resize(kept);
  pairs.strength.resize(kept);
  pairs.restLength.resize(kept);
}

void permutePairsAndTriads(ParticlePairs& pairs, ParticleTriads& triads, std::span<const std::uint32_t> newIndexOfOld) {
  constexpr std::size_t kChunk = 16384;
  const std::uint32_t* newIndex = newIndexOfOld.data();
  const auto permute = [&](AlignedArray<std::uint32_t>& indices) {
    std::uint32_t* values = indices.data();
    parallel::forEachChunk(indices.size(), kChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) {
        assert(values[i] < newIndexOfOld.size());  // Every index is a current particle's.
        values[i] = newIndex[values[i]];
      }
    });
  };
  permute(pairs.a), permute(pairs.b);
  permute(triads.a), permute(triads.b), permute(triads.c);
}

void remapTriads(ParticleTriads& triads, std::span<const std::uint32_t> newIndexOfOld) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < triads.size(); ++i) {
    const std::uint32_t a = mapped(newIndexOfOld, triads.a[i]), b = mapped(newIndexOfOld, triads.b[i]),
                        c = mapped(newIndexOfOld, triads.c[i]);
    if (a == kRemovedIndex || b == kRemovedIndex || c == kRemovedIndex) continue;
    triads.a[kept] = a;
    triads.b[kept] = b;
    triads.c[kept] = c;
    triads.flags[kept] = triads.flags[i];
    triads.strength[kept] = triads.strength[i];
    triads.restAX[kept] = triads.restAX[i];
    triads.restAY[kept] = triads.restAY[i];
    triads.restBX[kept] = triads.restBX[i];
    triads.restBY[kept] = triads.restBY[i];
    triads.restCX[kept] = triads.restCX[i];
    triads.restCY[kept] = triads.restCY[i];
    ++kept;
  }
  for (auto* array : {&triads.a, &triads.b, &triads.c, &triads.flags}) array->resize(kept);
  for (auto* array : {&triads.strength, &triads.restAX, &triads.restAY, &triads.restBX, &triads.restBY,
                      &triads.restCX, &triads.restCY}) {
    array->resize(kept);
  }
}

void solveSprings(const ParticlePairs& pairs, const float* x, const float* y, float* vx, float* vy, float dt,
                  float springStrength) {
  if (!(dt > 0.0f)) return;
  const float strengthPerTime = springStrength / dt;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if ((pairs.flags[i] & kSpringParticle) == 0) continue;
    const std::uint32_t a = pairs.a[i], b = pairs.b[i];
    const float pax = x[a] + dt * vx[a], pay = y[a] + dt * vy[a];
    const float pbx = x[b] + dt * vx[b], pby = y[b] + dt * vy[b];
    const float dx = pbx - pax, dy = pby - pay;
    const float r1 = std::sqrt(dx * dx + dy * dy);
    if (!(r1 > 0.0f)) continue;  // Coincident: no direction to push along.
    // Unit direction first, so a tiny r1 cannot overflow (restLength - r1) / r1.
    const float inverseR = 1.0f / r1;
    // The pair's length error becomes (1 - 2 strength) of what it was: at most 0.5 (the whole
    // error in one substep), or a strong spring overshoots without bound. LiquidFun has no
    // clamp; its default (0.25, group strength 1) stays below it.
    const float k = std::min(strengthPerTime * pairs.strength[i], 0.5f / dt);
    const float magnitude = k * (pairs.restLength[i] - r1);
    const float fx = magnitude * (dx * inverseR), fy = magnitude * (dy * inverseR);
    vx[a] -= fx;
    vy[a] -= fy;
    vx[b] += fx;
    vy[b] += fy;
  }
}

void solveElastic(const ParticleTriads& triads, const float* x, const float* y, float* vx, float* vy, float dt,
                  float elasticStrength) {
  if (!(dt > 0.0f)) return;
  const float strengthPerTime = elasticStrength / dt;
  for (std::size_t i = 0; i < triads.size(); ++i) {
    if ((triads.flags[i] & kElasticParticle) == 0) continue;
    const std::uint32_t a = triads.a[i], b = triads.b[i], c = triads.c[i];
    float pax = x[a] + dt * vx[a], pay = y[a] + dt * vy[a];
    float pbx = x[b] + dt * vx[b], pby = y[b] + dt * vy[b];
    float pcx = x[c] + dt * vx[c], pcy = y[c] + dt * vy[c];
    const float mx = (pax + pbx + pcx) * (1.0f / 3.0f), my = (pay + pby + pcy) * (1.0f / 3.0f);
    pax -= mx, pay -= my, pbx -= mx, pby -= my, pcx -= mx, pcy -= my;
    const float oax = triads.restAX[i], oay = triads.restAY[i];
    const float obx = triads.restBX[i], oby = triads.restBY[i];
    const float ocx = triads.restCX[i], ocy = triads.restCY[i];
    float s = (oax * pay - oay * pax) + (obx * pby - oby * pbx) + (ocx * pcy - ocy * pcx);
    float co = (oax * pax + oay * pay) + (obx * pbx + oby * pby) + (ocx * pcx + ocy * pcy);
    const float norm = std::sqrt(s * s + co * co);
    if (norm > 0.0f && std::isfinite(norm)) {
      s /= norm;
      co /= norm;
    } else {
      s = 0.0f;  // Collapsed (or overflowing) triangle: restore the unrotated rest shape.
      co = 1.0f;
    }
    // Each corner goes (strength) of the way to its target: at most 1, the whole way (see
    // solveSprings).
    const float k = std::min(strengthPerTime * triads.strength[i], 1.0f / dt);
    vx[a] += k * ((co * oax - s * oay) - pax);
    vy[a] += k * ((s * oax + co * oay) - pay);
    vx[b] += k * ((co * obx - s * oby) - pbx);
    vy[b] += k * ((s * obx + co * oby) - pby);
    vx[c] += k * ((co * ocx - s * ocy) - pcx);
    vy[c] += k * ((s * ocx + co * ocy) - pcy);
  }
}

void permuteTriads(ParticleTriads& triads, std::span<const std::uint32_t> order,
                   AlignedArray<std::uint32_t>& indexScratch, AlignedArray<float>& valueScratch) {
  const auto permute = [&](auto& array, auto& scratch) {
    scratch.resize(order.size());
    for (std::size_t j = 0; j < order.size(); ++j) scratch[j] = array[order[j]];
    array.swap(scratch);
  };
  permute(triads.a, indexScratch), permute(triads.b, indexScratch), permute(triads.c, indexScratch);
  permute(triads.flags, indexScratch), permute(triads.strength, valueScratch);
  permute(triads.restAX, valueScratch), permute(triads.restAY, valueScratch), permute(triads.restBX, valueScratch);
  permute(triads.restBY, valueScratch), permute(triads.restCX, valueScratch), permute(triads.restCY, valueScratch);
}

bool springsAndElasticDisjoint(const ParticlePairs& pairs, const ParticleTriads& triads, std::size_t particleCount,
                               AlignedArray<std::uint8_t>& marks) {
  marks.resize(particleCount);
  std::fill(marks.begin(), marks.end(), std::uint8_t{0});
  for (std::size_t i = 0; i < triads.size(); ++i) {
    if ((triads.flags[i] & kElasticParticle) == 0) continue;
    marks[triads.a[i]] = marks[triads.b[i]] = marks[triads.c[i]] = 1;
  }
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if ((pairs.flags[i] & kSpringParticle) == 0) continue;
    if (marks[pairs.a[i]] || marks[pairs.b[i]]) return false;
  }
  return true;
}

}  // namespace surge::detail
