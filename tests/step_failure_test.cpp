// A step that fails part-way (a body coupling throws in a later substep, after the particle
// arrays were reordered) must leave the system consistent: every handle still finds its own
// particle, with its own colour, and the next step runs.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "surge/body_coupling.h"
#include "surge/particle_system.h"

namespace surge {
namespace {

class ThrowsInSubstep : public BodyCoupling {
 public:
  explicit ThrowsInSubstep(std::uint32_t substep) : substep_(substep) {}
  void beginStep(float, CoupledBodies&) override {}
  void findContacts(const SubstepParticles& particles, const CoupledBodies&, BodyContacts&) override {
    if (armed && particles.substep == substep_) throw std::runtime_error("coupling failed");
  }
  void collide(SubstepParticles&, CoupledBodies&) override {}
  void endStep(const CoupledBodies&) override {}
  bool armed = true;

 private:
  std::uint32_t substep_;
};

TEST(StepFailure, AThrowInALaterSubstepLeavesHandlesOnTheirParticles) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  ParticleSystem system(def);
  // A shuffled cloud, so the first substep's sort really reorders it; a unique colour each.
  std::vector<ParticleHandle> handles;
  std::vector<Vec2> start;
  for (int k = 0; k < 400; ++k) {
    const int i = (k * 97) % 400;
    ParticleDef p;
    p.position = {0.07f * static_cast<float>(i % 20), 0.07f * static_cast<float>(i / 20)};
    p.color = {static_cast<std::uint8_t>(k % 256), static_cast<std::uint8_t>(k / 256), 7, 255};
    handles.push_back(system.createParticle(p));
    start.push_back(p.position);
  }
  ThrowsInSubstep coupling(1);
  system.setBodyCoupling(&coupling);
  EXPECT_THROW(system.step(1.0f / 60.0f, 3), std::runtime_error);
  for (std::size_t k = 0; k < handles.size(); ++k) {
    const std::uint32_t i = system.indexOf(handles[k]);
    EXPECT_EQ(system.handleAt(i), handles[k]);
    const Color c = system.colors()[i];
    ASSERT_EQ(c.r + 256 * c.g, static_cast<int>(k)) << "handle " << k << " finds another particle's colour";
    const Vec2 p = system.position(handles[k]);
    ASSERT_LT(std::hypot(p.x - start[k].x, p.y - start[k].y), 0.01f) << "handle " << k << " finds another particle";
  }
  coupling.armed = false;
  system.step(1.0f / 60.0f, 3);
  EXPECT_EQ(system.particleCount(), 400u);
}

}  // namespace
}  // namespace surge
