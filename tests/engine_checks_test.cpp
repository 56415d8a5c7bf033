// Argument checks at the algorithms' entry points (sizes, the Data's model,
// frame indices) and the detection of a singular articulated inertia in ABA:
// a clear error naming the function / joint instead of out-of-bounds access or
// a silent NaN.
#include <cmath>
#include <limits>

#include "fulcrum/engine/engine.h"
#include "fulcrum/sim/world.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

template <class E, class F>
std::string messageOf(F f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "no exception";
}

Model chain(int n, bool floating) {
  ModelBuilder b("chain" + std::to_string(n));
  b.addRoot("l0", Inertia(1.0, Vec3(0, 0, 0.1), Vec3(0.01, 0.01, 0.01).asDiagonal()), floating);
  for (int i = 1; i <= n; ++i) {
    ModelBuilder::JointSpec j;
    j.name = "j" + std::to_string(i);
    j.axis = i % 2 ? Vec3::UnitY() : Vec3::UnitX();
    j.placement = Transform(Mat3::Identity(), Vec3(0, 0, 0.2));
    b.addLink("l" + std::to_string(i - 1), j, "l" + std::to_string(i),
              Inertia(1.0, Vec3(0, 0, 0.1), Vec3(0.01, 0.01, 0.002).asDiagonal()));
  }
  return b.build();
}

TEST(EngineChecks, InputSizesAreCheckedAtEveryEntryPoint) {
  const Model m = chain(3, true);
  Data d(m);
  const VecX q = m.neutral(), v = VecX::Zero(m.nv), bad = VecX::Zero(m.nv + 1);
  using IA = std::invalid_argument;
  const VecX badq = VecX::Zero(m.nq + 1);
  EXPECT_EQ(messageOf<IA>([&] { aba(m, d, badq, v, v); }), "aba: q has size 11, model 'chain3' needs 10");
  EXPECT_EQ(messageOf<IA>([&] { aba(m, d, q, bad, v); }), "aba: v has size 10, model 'chain3' needs 9");
  EXPECT_EQ(messageOf<IA>([&] { aba(m, d, q, v, bad); }), "aba: tau has size 10, model 'chain3' needs 9");
  std::vector<Force> fext(m.nb - 1);
  EXPECT_EQ(messageOf<IA>([&] { aba(m, d, q, v, v, &fext); }), "aba: fext has size 3, model 'chain3' needs 4");
  EXPECT_EQ(messageOf<IA>([&] { rnea(m, d, q, v, bad); }), "rnea: a has size 10, model 'chain3' needs 9");
  EXPECT_EQ(messageOf<IA>([&] { rnea(m, d, q, v, v, &fext); }), "rnea: fext has size 3, model 'chain3' needs 4");
  EXPECT_EQ(messageOf<IA>([&] { crba(m, d, VecX::Zero(3)); }), "crba: q has size 3, model 'chain3' needs 10");
  EXPECT_EQ(messageOf<IA>([&] { nonLinearEffects(m, d, q, bad); }), "nonLinearEffects: v has size 10, model 'chain3' needs 9");
  EXPECT_EQ(messageOf<IA>([&] { generalizedGravity(m, d, VecX()); }), "generalizedGravity: q has size 0, model 'chain3' needs 10");
  EXPECT_EQ(messageOf<IA>([&] { forwardKinematics(m, d, q, v, bad); }), "forwardKinematics: a has size 10, model 'chain3' needs 9");
  EXPECT_EQ(messageOf<IA>([&] { computeCentroidalMomentum(m, d, q, bad); }),
            "computeCentroidalMomentum: v has size 10, model 'chain3' needs 9");
  EXPECT_EQ(messageOf<IA>([&] { kineticEnergy(m, d, q, bad); }), "kineticEnergy: v has size 10, model 'chain3' needs 9");
  EXPECT_EQ(messageOf<IA>([&] { centerOfMass(m, d, badq); }), "centerOfMass: q has size 11, model 'chain3' needs 10");
  forwardKinematics(m, d, q, v);
  EXPECT_EQ(messageOf<IA>([&] { frameJacobian(m, d, static_cast<int>(m.frames.size())); }),
            "frameJacobian: frame index 4 is out of range (model 'chain3' has 4 frames)");
  EXPECT_EQ(messageOf<IA>([&] { frameVelocityWorldAligned(m, d, -1); }),
            "frameVelocityWorldAligned: frame index -1 is out of range (model 'chain3' has 4 frames)");
  // Good sizes still work.
  EXPECT_TRUE(aba(m, d, q, v, v).allFinite());
}

TEST(EngineChecks, DataOfAnotherModelIsRefused) {
  const Model a = chain(3, false), b = chain(4, false);
  Data da(a);
  const VecX q = b.neutral(), v = VecX::Zero(b.nv);
  const std::string msg = messageOf<std::invalid_argument>([&] { aba(b, da, q, v, v); });
  EXPECT_EQ(msg, "aba: the Data was made for another model (nq 3, nv 3, 3 bodies, 4 frames), model 'chain4' has nq 4, "
                 "nv 4, 4 bodies, 5 frames");
  EXPECT_NE(messageOf<std::invalid_argument>([&] { crba(b, da, q); }).find("crba: the Data was made for another model"),
            std::string::npos);
  EXPECT_NE(messageOf<std::invalid_argument>([&] { updateFramePlacements(b, da); }).find("another model"),
            std::string::npos);
}

// Two coaxial revolute joints with a massless link between them: the model
// loads (the outer joint's subtree has inertia about the axis), but the inner
// joint's articulated inertia is zero, so M is singular. ABA says so, naming
// the joint, instead of returning NaN.
Model coaxialMassless() {
  ModelBuilder b("coaxial");
  b.addRoot("base", Inertia::Zero(), false);
  ModelBuilder::JointSpec j1;
  j1.name = "inner";
  j1.axis = Vec3::UnitZ();
  b.addLink("base", j1, "massless", Inertia::Zero());
  ModelBuilder::JointSpec j2;
  j2.name = "outer";
  j2.axis = Vec3::UnitZ();
  j2.placement = Transform(Mat3::Identity(), Vec3(0, 0, 0.1));
  b.addLink("massless", j2, "load", Inertia(1.0, Vec3(0.1, 0, 0), Vec3(0.01, 0.01, 0.01).asDiagonal()));
  return b.build();
}

TEST(EngineChecks, SingularArticulatedInertiaIsReportedWithTheJoint) {
  const Model m = coaxialMassless();
  Data d(m);
  const VecX q = VecX::Zero(2), v = VecX::Zero(2), tau = VecX::Constant(2, 0.1);
  const std::string msg = messageOf<ModelError>([&] { aba(m, d, q, v, tau); });
  EXPECT_NE(msg.find("aba: the articulated inertia of joint 'inner' is singular"), std::string::npos) << msg;
  // The mass matrix is indeed singular: its determinant vanishes to round-off.
  const MatX M = crba(m, d, q);
  EXPECT_LT(std::abs(M.determinant()), 1e-15 * M.squaredNorm());
  // With armature on the inner joint the same model is regular again and ABA
  // agrees with the CRBA solve.
  Model ma = m;
  ma.armature[m.jointV(m.jointIndex("inner"))] = 0.01;
  Data da(ma);
  const VecX qdd = aba(ma, da, q, v, tau);
  MatX Ma = crba(ma, da, q);
  for (int k = 0; k < ma.nv; ++k) Ma(k, k) += ma.armature[k];
  const VecX ref = Ma.ldlt().solve(tau - generalizedGravity(ma, da, q));
  EXPECT_LT((qdd - ref).norm(), 1e-12 * ref.norm());
}

TEST(EngineChecks, TheWorldReportsASingularModelAsAStatus) {
  sim::World w(coaxialMassless(), std::make_shared<sim::StaticGround>(), {}, {}, sim::WorldConfig{});
  w.reset(VecX::Zero(2), VecX::Zero(2));
  const std::uint64_t h0 = w.stateHash();
  EXPECT_EQ(w.step(), sim::StepStatus::Diverged);
  EXPECT_EQ(w.stateHash(), h0);
  EXPECT_NE(w.lastError().find("simulation failed at step 1"), std::string::npos) << w.lastError();
  EXPECT_NE(w.lastError().find("joint 'inner' is singular"), std::string::npos) << w.lastError();
  EXPECT_EQ(w.state().step, 0);
}

}  // namespace
}  // namespace fulcrum::test
