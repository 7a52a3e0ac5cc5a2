#pragma once
// Material forces between particles, LiquidFun's model (b2ParticleSystem's SolveViscous,
// SolvePowder, SolveRepulsive, SolveTension and SolveSolid): viscous, powder, repulsive,
// surface tension and solid-group ejection.
//
// Each function works on ONE tile's ContactBuffer in the batched solve layout; padding
// contacts (a == b) are skipped. Velocities change in place in contact-slot order
// (Gauss-Seidel, as LiquidFun). With `wallShares` (the scene has wall particles) side a's
// change is scaled by contacts.wallShares(c).a and side b's by its .b, as in pressure.cpp;
// without, both by 1, so each pair's changes are equal and opposite. A contact's flags are
// flags[a] | flags[b]; n is the unit normal from a to b and w the contact weight.

#include <cstdint>

#include "aligned_array.h"
#include "contact_buffer.h"

namespace surge::detail {

/// The contacts a kernel visits: every slot of the tile (checking its gate), or a list of
/// slots already known to pass it (from listMaterialContacts), so a stage whose material
/// is a small part of the scene does not walk every contact.
struct ContactSelection {
  const std::uint32_t* slots = nullptr;
  std::size_t count = 0;
  bool all = true;
  static ContactSelection of(const AlignedArray<std::uint32_t>& list) { return {list.data(), list.size(), false}; }
};

/// Per tile, the contact slots of each material stage, in slot order. `rigid`: contacts
/// between different groups with a rigid group's particle on either side (rigid damping's).
struct MaterialContacts {
  AlignedArray<std::uint32_t> viscous, powder, repulsive, tensile, ejection, rigid;
};

/// One pass over a tile's contacts: fills the lists of the stages whose flag is in
/// `features` (kViscousParticle, kPowderParticle, kRepulsiveParticle, kTensileParticle;
/// `ejection` when group and depth are given; `rigid` when `rigidOf`, each particle's rigid
/// group or -1, is given with group), with the same gates as the kernels below.
void listMaterialContacts(const ContactBuffer& contacts, const std::uint32_t* flags, const std::int32_t* group,
                          const float* depth, std::uint32_t features, MaterialContacts& out,
                          const std::int32_t* rigidOf = nullptr);

/// The particles' material words (material_gates.h) for particles [begin, end): the flags
/// of `features`, kWordDeep where depth (if given) is positive, kWordRigid where rigidOf (if
/// given) is not negative, the group field from group (if given; slots below
/// kPackedGroupLimit). materialLists: the lists a scene fills (kWord* bits). The stage packs
/// the words once per substep and lists every tile from them (the kernel table's
/// listMaterialContacts).
void packMaterialWords(std::size_t begin, std::size_t end, const std::uint32_t* flags, const std::int32_t* group,
                       const float* depth, std::uint32_t features, const std::int32_t* rigidOf, std::uint32_t* words);
std::uint32_t materialLists(std::uint32_t features, bool solids, bool rigids);

struct MaterialParams {
  float viscousStrength = 0.0f;    // def.viscousStrength (dimensionless per substep)
  float powderImpulse = 0.0f;      // powderStrength * v_c  (v_c = D / dt)
  float repulsiveImpulse = 0.0f;   // repulsiveStrength * v_c
  float tensionPressure = 0.0f;    // surfaceTensionPressureStrength * v_c
  float tensionNormal = 0.0f;      // surfaceTensionNormalStrength * v_c
  float maxVelocityChange = 0.0f;  // 0.5 * v_c (LiquidFun's max particle force)
  float ejectionPerDepth = 0.0f;   // ejectionStrength / dt
  float minWeight = 1.0f;          // w0
};

/// Contacts with kViscousParticle: f = viscousStrength * w * (v_b - v_a); v_a += f, v_b -= f.
void solveViscous(const ContactBuffer& contacts, const std::uint32_t* flags, float* vx, float* vy,
                  const MaterialParams& p, bool wallShares, ContactSelection selection = {});

/// Contacts with kPowderParticle and w > 0.25: f = powderImpulse * (w - 0.25) * n; v_a -= f, v_b += f.
void solvePowder(const ContactBuffer& contacts, const std::uint32_t* flags, float* vx, float* vy,
                 const MaterialParams& p, bool wallShares, ContactSelection selection = {});

/// Contacts with kRepulsiveParticle between different groups (kNoGroup counts as a group):
/// f = repulsiveImpulse * w * n; v_a -= f, v_b += f.
void solveRepulsive(const ContactBuffer& contacts, const std::uint32_t* flags, const std::int32_t* group, float* vx,
                    float* vy, const MaterialParams& p, bool wallShares, ContactSelection selection = {});

/// Tension, pass 1, contacts with kTensileParticle: s = (1 - w) w n; tension[a] -= s,
/// tension[b] += s. The caller zeroes tensionX/Y and calls this for every tile (even tiles,
/// then odd tiles) before any pass 2.
void accumulateTension(const ContactBuffer& contacts, const std::uint32_t* flags, float* tensionX, float* tensionY,
                       ContactSelection selection = {});

/// Tension, pass 2, contacts with kTensileParticle:
/// fn = min(tensionPressure (weight[a] + weight[b] - 2 w0) + tensionNormal dot(t_b - t_a, n),
/// maxVelocityChange) * w; v_a -= fn n, v_b += fn n.
void solveTension(const ContactBuffer& contacts, const std::uint32_t* flags, const float* weight,
                  const float* tensionX, const float* tensionY, float* vx, float* vy, const MaterialParams& p,
                  bool wallShares, ContactSelection selection = {});

/// Solid groups: contacts between different groups (group[a] != group[b], kNoGroup counts
/// as a group id) are pushed apart by depth: f = ejectionPerDepth (depth[a] + depth[b]) w n;
/// v_a -= f, v_b += f. depth is 0 outside solid groups.
void solveEjection(const ContactBuffer& contacts, const std::int32_t* group, const float* depth, float* vx, float* vy,
                   const MaterialParams& p, bool wallShares, ContactSelection selection = {});

}  // namespace surge::detail
