#include "barrier.h"

#include <algorithm>
#include <cmath>

#include "sorted_ranges.h"
#include "step/features.h"
#include "surge/particle_flags.h"
#include "system_state.h"

namespace surge::detail {
namespace {

// s, the crossing's place along the segment, at time t; false unless within [0, 1].
bool placeAt(double t, double pbaX, double pbaY, double vbaX, double vbaY, double pcaX, double pcaY, double vcaX,
             double vcaY, double& s) {
  const double qbaX = pbaX + t * vbaX, qbaY = pbaY + t * vbaY;
  const double qcaX = pcaX + t * vcaX, qcaY = pcaY + t * vcaY;
  const double length2 = qbaX * qbaX + qbaY * qbaY;
  if (!(length2 > 0.0)) return false;  // The pair's particles coincide then: no segment.
  s = (qbaX * qcaX + qbaY * qcaY) / length2;
  return s >= 0.0 && s <= 1.0;
}

double crossProduct(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

}  // namespace

bool barrierCrossing(double pbaX, double pbaY, double vbaX, double vbaY, double pcaX, double pcaY, double vcaX,
                     double vcaY, double tMax, double& s) {
  // cross(pba + t vba, pca + t vca) = e2 t^2 + e1 t + e0.
  const double e2 = crossProduct(vbaX, vbaY, vcaX, vcaY);
  const double e1 = crossProduct(pbaX, pbaY, vcaX, vcaY) - crossProduct(pcaX, pcaY, vbaX, vbaY);
  const double e0 = crossProduct(pbaX, pbaY, pcaX, pcaY);
  const auto within = [&](double t) {
    return t >= 0.0 && t < tMax && placeAt(t, pbaX, pbaY, vbaX, vbaY, pcaX, pcaY, vcaX, vcaY, s);
  };
  if (e2 == 0.0) {
    if (e1 == 0.0) return false;
    return within(-e0 / e1);
  }
  const double discriminant = e1 * e1 - 4.0 * e0 * e2;
  if (!(discriminant >= 0.0)) return false;
  const double root = std::sqrt(discriminant);
  double t1 = (-e1 - root) / (2.0 * e2), t2 = (-e1 + root) / (2.0 * e2);
  if (t1 > t2) std::swap(t1, t2);
  return within(t1) || within(t2);
}

void solveBarriers(SystemState& s) {
  ParticleStore& p = s.particles;
  BarrierScratch& scratch = s.barrier;
  scratch.clear();
  const std::size_t n = p.size();
  const float* x = p.positionX.data();
  const float* y = p.positionY.data();
  float* vx = p.velocityX.data();
  float* vy = p.velocityY.data();
  const std::uint32_t* flags = p.flags.data();
  const std::int32_t* group = p.group.data();
  const bool rigid = (s.features & kFeatureRigidGroups) != 0;
  const std::span<const std::int32_t> rigidIndex = s.groupTables.rigidIndex;
  if (rigid) {
    computeRigidMotions(p.group.span(), rigidIndex, s.groupTables.rigidCount, flags, x, y, vx, vy, s.substep.dt,
                        scratch.rigidSums, scratch.rigidMotions);
  }
  // A particle's velocity at its place: its group's rigid motion, or its own.
  const auto velocityOf = [&](std::uint32_t i, float& ux, float& uy) {
    const std::int32_t r = rigid ? rigidGroupOf(group[i], flags[i], rigidIndex) : -1;
    if (r >= 0) {
      rigidVelocityAt(scratch.rigidMotions[static_cast<std::size_t>(r)], x[i], y[i], ux, uy);
    } else {
      ux = vx[i], uy = vy[i];
    }
  };
  const double tMax = kBarrierCollisionTime * s.substep.dt;
  // A particle moves at most D a substep (after the velocity limit), and so does the
  // segment: one that can reach it in this substep's move is within 2 D of its box.
  const float reach = 2.0f * s.substep.diameter;
  const float maxSpan = kMaxBarrierSpanDiameters * s.substep.diameter;
  const ParticlePairs& pairs = s.pairs;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!(pairs.flags[k] & kBarrierParticle)) continue;
    const std::uint32_t a = pairs.a[k], b = pairs.b[k];
    if (a >= n || b >= n) continue;
    if (!(std::fabs(x[b] - x[a]) <= maxSpan && std::fabs(y[b] - y[a]) <= maxSpan)) continue;  // Torn apart.
    float vax, vay, vbx, vby;
    velocityOf(a, vax, vay);
    velocityOf(b, vbx, vby);
    const Vec2 lo = {std::min(x[a], x[b]) - reach, std::min(y[a], y[b]) - reach};
    const Vec2 hi = {std::max(x[a], x[b]) + reach, std::max(y[a], y[b]) + reach};
    scratch.ranges.clear();
    sortedRangesInBox(s, lo, hi, scratch.ranges);
    const double pbaX = double(x[b]) - x[a], pbaY = double(y[b]) - y[a];
    const double vbaX = double(vbx) - vax, vbaY = double(vby) - vay;
    for (const IndexRange range : scratch.ranges) {
      for (std::uint32_t c = range.begin; c < range.end; ++c) {
        if (group[c] == group[a] || group[c] == group[b] || (flags[c] & kWallParticle)) continue;
        if (!(x[c] >= lo.x && x[c] <= hi.x && y[c] >= lo.y && y[c] <= hi.y)) continue;
        float vcx, vcy;
        velocityOf(c, vcx, vcy);
        double place = 0.0;
        if (!barrierCrossing(pbaX, pbaY, vbaX, vbaY, double(x[c]) - x[a], double(y[c]) - y[a], double(vcx) - vax,
                             double(vcy) - vay, tMax, place))
          continue;
        const float dvx = static_cast<float>(vax + place * vbaX - vcx);
        const float dvy = static_cast<float>(vay + place * vbaY - vcy);
        vx[c] += dvx, vy[c] += dvy;
        scratch.hits.push_back({c, dvx, dvy});
        // A rigid group takes the change as a whole (the rigid stage spreads the particle's
        // change the same way); later pairs see the group's new motion.
        const std::int32_t r = rigid ? rigidGroupOf(group[c], flags[c], rigidIndex) : -1;
        if (r >= 0) {
          RigidMotion& m = scratch.rigidMotions[static_cast<std::size_t>(r)];
          m.velocityX += dvx / m.count, m.velocityY += dvy / m.count;
          if (m.inertia > 0.0)
            m.angularVelocity += crossProduct(x[c] - m.centerX, y[c] - m.centerY, dvx, dvy) / m.inertia;
        }
      }
    }
  }
}

void restoreBarrierHits(SystemState& s) {
  float* vx = s.particles.velocityX.data();
  float* vy = s.particles.velocityY.data();
  for (const BarrierHit& hit : s.barrier.hits) vx[hit.particle] -= hit.dvx, vy[hit.particle] -= hit.dvy;
  s.barrier.clear();
}

}  // namespace surge::detail
