// Materials: solid groups' depth, the per-material contact lists, the per-contact material
// forces, colour mixing, elastic triads and springs, and rigid groups.

#include <algorithm>

#include "barrier.h"
#include "color_mixing.h"
#include "material_forces.h"
#include "material_gates.h"
#include "pairs_triads.h"
#include "reactive.h"
#include "rigid_damping.h"
#include "rigid_groups.h"
#include "solid_groups.h"
#include "stage_helpers.h"
#include "stage_table.h"

namespace surge::detail {
namespace {

MaterialParams materialParams(const SystemState& s) {
  const SubstepConstants& c = s.substep;
  const ParticleSystemDef& d = s.def;
  MaterialParams m;
  // At most 0.5: a pair's velocity difference becomes (1 - 2 viscousStrength w) of what it
  // was, so 0.5 equalises it at w = 1 and more would overshoot without bound. LiquidFun's
  // default (0.25) is below the bound.
  m.viscousStrength = std::min(d.viscousStrength, 0.5f);
  m.powderImpulse = d.powderStrength * c.criticalVelocity;
  m.repulsiveImpulse = d.repulsiveStrength * c.criticalVelocity;
  m.tensionPressure = d.surfaceTensionPressureStrength * c.criticalVelocity;
  m.tensionNormal = d.surfaceTensionNormalStrength * c.criticalVelocity;
  m.maxVelocityChange = 0.5f * c.criticalVelocity;
  m.ejectionPerDepth = d.ejectionStrength / c.dt;
  return m;
}

bool wallShares(const SystemState& s) { return (s.features & kWallParticle) != 0; }

// kernel(tile's contacts, its listed slots) for every tile, even tiles then odd tiles.
template <class Kernel>
void solveListed(SystemState& s, AlignedArray<std::uint32_t> MaterialContacts::*list, Kernel&& kernel) {
  forEachTileByParity(s.tiles.size(), [&](std::size_t t) {
    kernel(s.tileContacts[t], ContactSelection::of(s.tileMaterials[t].*list));
  });
}

}  // namespace

// Solid groups that changed get their depth, from this substep's contacts.
bool stageDepth(SystemState& s) {
  GroupTables& tables = s.groupTables;
  if (!tables.anySolidStale) return false;
  ParticleStore& p = s.particles;
  computeSolidDepth(std::span<const ContactBuffer>(s.tileContacts.data(), s.tiles.size()), p.group.span(),
                    tables.staleSolid, s.substep.diameter, p.depth.span(), s.depthScratch);
  for (std::size_t g = 0; g < tables.staleSolid.size(); ++g) {
    if (!tables.staleSolid[g]) continue;
    s.groups[g].depthStale = false;
    tables.staleSolid[g] = 0;
  }
  tables.anySolidStale = false;
  return true;
}

// One pass over the contacts lists, per tile, the contacts of each material stage (and of
// rigid damping), so a material that is a small part of the scene does not walk every contact.
bool stageMaterialContacts(SystemState& s) {
  ParticleStore& p = s.particles;
  if (s.tileMaterials.size() < s.tiles.size()) s.tileMaterials.resize(s.tiles.size());
  const bool solids = (s.features & kFeatureSolidGroups) != 0;
  const std::int32_t* rigidOf = nullptr;
  if (s.features & kFeatureRigidGroups) {
    markRigidParticles(s);
    rigidOf = s.rigidDamping.rigidOf.data();
  }
  const bool rigids = rigidOf != nullptr;
  const bool groups = solids || rigids || (s.features & kRepulsiveParticle) != 0;
  // Group slots pack into the words below kPackedGroupLimit; past it the kernel reads them whole.
  const bool packedGroups = s.groups.size() < kPackedGroupLimit;
  s.materialWords.resize(p.size());
  std::uint32_t* words = s.materialWords.data();
  forEachParticleChunk(p.size(), [&](std::size_t begin, std::size_t end) {
    packMaterialWords(begin, end, p.flags.data(), groups && packedGroups ? p.group.data() : nullptr,
                      solids ? p.depth.data() : nullptr, s.features, rigidOf, words);
  });
  const std::int32_t* wholeGroups = groups && !packedGroups ? p.group.data() : nullptr;
  const std::uint32_t lists = materialLists(s.features, solids, rigids);
  parallel::forEachTask(s.tiles.size(), [&](std::size_t t) {
    s.kernels->listMaterialContacts(s.tileContacts[t], words, wholeGroups, lists, s.tileMaterials[t]);
  });
  return true;
}

bool stageViscous(SystemState& s) {
  ParticleStore& p = s.particles;
  const MaterialParams m = materialParams(s);
  solveListed(s, &MaterialContacts::viscous, [&](const ContactBuffer& contacts, ContactSelection listed) {
    solveViscous(contacts, p.flags.data(), p.velocityX.data(), p.velocityY.data(), m, wallShares(s), listed);
  });
  return true;
}

bool stageRepulsive(SystemState& s) {
  ParticleStore& p = s.particles;
  const MaterialParams m = materialParams(s);
  solveListed(s, &MaterialContacts::repulsive, [&](const ContactBuffer& contacts, ContactSelection listed) {
    solveRepulsive(contacts, p.flags.data(), p.group.data(), p.velocityX.data(), p.velocityY.data(), m, wallShares(s),
                   listed);
  });
  return true;
}

bool stagePowder(SystemState& s) {
  ParticleStore& p = s.particles;
  const MaterialParams m = materialParams(s);
  solveListed(s, &MaterialContacts::powder, [&](const ContactBuffer& contacts, ContactSelection listed) {
    solvePowder(contacts, p.flags.data(), p.velocityX.data(), p.velocityY.data(), m, wallShares(s), listed);
  });
  return true;
}

bool stageTensile(SystemState& s) {
  ParticleStore& p = s.particles;
  const std::size_t n = p.size();
  s.tensionX.resize(n);
  s.tensionY.resize(n);
  float* tx = s.tensionX.data();
  float* ty = s.tensionY.data();
  forEachParticleChunk(n, [&](std::size_t begin, std::size_t end) {
    std::fill(tx + begin, tx + end, 0.0f);
    std::fill(ty + begin, ty + end, 0.0f);
  });
  solveListed(s, &MaterialContacts::tensile, [&](const ContactBuffer& contacts, ContactSelection listed) {
    accumulateTension(contacts, p.flags.data(), tx, ty, listed);
  });
  const MaterialParams m = materialParams(s);
  solveListed(s, &MaterialContacts::tensile, [&](const ContactBuffer& contacts, ContactSelection listed) {
    solveTension(contacts, p.flags.data(), p.weight.data(), tx, ty, p.velocityX.data(), p.velocityY.data(), m,
                 wallShares(s), listed);
  });
  return true;
}

bool stageReactive(SystemState& s) { return updateReactivePairsAndTriads(s); }

// After the velocity limit, before the barrier (LiquidFun's order).
bool stageRigidDamping(SystemState& s) { return solveRigidDamping(s); }

bool stageEjection(SystemState& s) {
  ParticleStore& p = s.particles;
  const MaterialParams m = materialParams(s);
  solveListed(s, &MaterialContacts::ejection, [&](const ContactBuffer& contacts, ContactSelection listed) {
    solveEjection(contacts, p.group.data(), p.depth.data(), p.velocityX.data(), p.velocityY.data(), m, wallShares(s),
                  listed);
  });
  return true;
}

// Colours are cold: a current particle's colour is at cold.order[i] once this step has
// sorted (composeColdOrder of this substep has run), else at i.
bool stageColorMixing(SystemState& s) {
  ParticleStore& p = s.particles;
  const std::uint32_t* coldIndex = s.cold.pending ? s.cold.order.data() : nullptr;
  const std::int32_t k = colorMixingFactor(s.def.colorMixingStrength);
  forEachTileByParity(s.tiles.size(), [&](std::size_t t) {
    mixColors(s.tileContacts[t], p.flags.data(), coldIndex, p.color.data(), k);
  });
  return true;
}

namespace {

// The spring pairs (not the barrier pairs) in waves, for the kernel (link_waves.h); the pairs
// keep their creation order, which the barrier stage reads, so the waves hold pair indices.
void solveSpringsByWaves(SystemState& s) {
  const ParticlePairs& pairs = s.pairs;
  LinkWaves& waves = s.springWaves;
  if (waves.stale(s.linksAdded, pairs.size())) {
    waves.selected.clear(), waves.columnA.clear(), waves.columnB.clear();
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      if ((pairs.flags[k] & kSpringParticle) == 0) continue;
      waves.selected.push_back(static_cast<std::uint32_t>(k));
      waves.columnA.push_back(pairs.a[k]), waves.columnB.push_back(pairs.b[k]);
    }
    const std::span<const std::uint32_t> ends[] = {waves.columnA.span(), waves.columnB.span()};
    buildLinkWaves(ends, s.particles.size(), waves);
    for (std::uint32_t& k : waves.order) k = waves.selected[k];
    waves.markBuilt(s.linksAdded, pairs.size());
  }
  ParticleStore& p = s.particles;
  s.kernels->solveSpringWaves(pairs, waves.order.span(), waves.ends, p.positionX.data(), p.positionY.data(),
                              p.velocityX.data(), p.velocityY.data(), s.substep.dt, s.def.springStrength);
}

}  // namespace

// Pairs and triads are solved with the bits of a serial sweep in creation order (LiquidFun's
// Gauss-Seidel), wave by wave (link_waves.h). When no particle is in both a spring and an
// elastic triad, the springs run beside the triads (their order against each other then
// changes no bit), and the spring stage finds them done (StepProfile::springsBesideElastic).
bool stageElastic(SystemState& s) {
  if (s.triads.size() == 0) return false;
  ParticleStore& p = s.particles;
  LinkOverlap& overlap = s.linkOverlap;
  const bool withSprings = (s.features & kSpringParticle) != 0 && s.pairs.size() != 0;
  if (withSprings && overlap.checkedAt != s.linksAdded) {
    overlap.disjoint = springsAndElasticDisjoint(s.pairs, s.triads, p.size(), overlap.marks);
    overlap.checkedAt = s.linksAdded;
  }
  LinkWaves& waves = s.elasticWaves;
  if (waves.stale(s.linksAdded, s.triads.size())) {
    // Triads sorted by wave give the creation order's bits (link_waves.h) and let the
    // kernel solve a vector of them at once.
    const std::span<const std::uint32_t> corners[] = {s.triads.a.span(), s.triads.b.span(), s.triads.c.span()};
    buildLinkWaves(corners, p.size(), waves);
    permuteTriads(s.triads, waves.order.span(), waves.columnA, waves.values);
    waves.markBuilt(s.linksAdded, s.triads.size());
  }
  const auto elastic = [&] {
    s.kernels->solveElasticWaves(s.triads, waves.ends, p.positionX.data(), p.positionY.data(), p.velocityX.data(),
                                 p.velocityY.data(), s.substep.dt, s.def.elasticStrength);
  };
  if (!(withSprings && overlap.disjoint)) {
    elastic();
    return true;
  }
  overlap.springsSolvedAt = s.substepCount;
  ++s.profile.springsBesideElastic;
  parallel::forEachTask(2, [&](std::size_t task) {
    if (task == 0) {
      elastic();
    } else {
      solveSpringsByWaves(s);
    }
  });
  return true;
}

bool stageSpring(SystemState& s) {
  if (s.pairs.size() == 0) return false;
  if (s.linkOverlap.springsSolvedAt == s.substepCount) return true;  // Beside the elastic triads.
  solveSpringsByWaves(s);
  return true;
}

// After the velocity limit, before the body collision (LiquidFun's order); the integrate
// stage takes the changes back after the move.
bool stageBarrier(SystemState& s) {
  if (s.pairs.size() == 0) return false;
  solveBarriers(s);
  return true;
}

// After the velocity limit and the body collision (LiquidFun's order).
bool stageRigid(SystemState& s) {
  ParticleStore& p = s.particles;
  solveRigidGroups(p.group.span(), s.groupTables.rigidIndex, s.groupTables.rigidCount, p.flags.data(),
                   p.positionX.data(), p.positionY.data(), p.velocityX.data(), p.velocityY.data(), s.substep.dt,
                   s.rigidSums, s.rigidMotions);
  // Each rigid group's frame moves with it over the substep (LiquidFun's transform):
  // rotated by Omega dt about the centre, carried by V dt.
  const double dt = s.substep.dt;
  for (std::size_t g = 0; g < s.groupTables.rigidIndex.size(); ++g) {
    const std::int32_t r = s.groupTables.rigidIndex[g];
    if (r < 0 || s.rigidMotions[static_cast<std::size_t>(r)].count == 0) continue;
    const RigidMotion& m = s.rigidMotions[static_cast<std::size_t>(r)];
    GroupRecord& group = s.groups[g];
    const double dx = group.frameX - m.centerX, dy = group.frameY - m.centerY;
    group.frameX += m.cosMinusOne * dx - m.sine * dy + m.velocityX * dt;
    group.frameY += m.sine * dx + m.cosMinusOne * dy + m.velocityY * dt;
    group.frameAngle += m.angularVelocity * dt;
  }
  return true;
}

}  // namespace surge::detail
