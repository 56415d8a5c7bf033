// Results do not depend on where the robot is in the world.
//
// The same state is evaluated at the world origin and with the whole scene
// (base or fixed-base mounting, ground, contact anchors, external wrench
// points) translated by 1 m, 1 km and 10 km. Translations and base positions
// are multiples of 2^-20 m, so the translated scene is exactly representable
// and any difference is the engine's own rounding. The algorithms take their
// spatial quantities about a point on the robot (data.origin), so ddq, M, the
// RNEA torques, the centroidal quantities, the contact forces and the sensor
// readings must agree to kTol relative (docs/conventions.md, "Where spatial
// quantities are taken").
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "fulcrum/engine/engine.h"
#include "fulcrum/robots/urdf_loader.h"
#include "fulcrum/sim/world.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

constexpr double kTol = 1e-13;
const double kShifts[] = {1.0, 1000.0, 10000.0};

// Round to a multiple of 2^-20 (exact under translations up to 2^32 m).
double quantize(double x) { return std::ldexp(std::round(std::ldexp(x, 20)), -20); }
Vec3 quantize(const Vec3& x) { return Vec3(quantize(x.x()), quantize(x.y()), quantize(x.z())); }

// A translation with all three components non-zero (a diagonal walk away).
Vec3 shiftBy(double s) { return Vec3(s, -0.5 * s, 0.25 * s); }

template <class A, class B>
double rel(const A& a, const B& b) {
  const double scale = std::max(b.cwiseAbs().maxCoeff(), 1e-300);
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

struct Outputs {
  VecX ddq, tau, tau_ext;
  MatX M;
  Mat6X Ag;
  Vec6 hg_fk, hg_aba, hg_rnea;
  Vec3 rcom, vcom;
  Mat6X J;
};

// Every algorithm on (model, q) with a velocity, a torque, an acceleration, one
// external force per body at a point fixed on the body, and one force at a world point.
Outputs evaluate(const Model& m, const VecX& q, const VecX& v, const VecX& tau, const VecX& a,
                 const std::vector<Vec3>& body_points, const Vec3& world_point, const Vec3& shift) {
  Data d(m);
  Outputs o;
  forwardKinematics(m, d, q);
  std::vector<Force> fext(m.nb);
  for (int b = 0; b < m.nb; ++b) {
    // A force at a body-fixed point (its offset from the body origin, world axes).
    const Vec3 f(0.3 * (b + 1), -0.2, 0.5);
    fext[b] = forceAtOffset(d.oMi[b].R * body_points[b], f, Vec3(0.01, 0.02, -0.03));
  }
  fext[m.nb - 1] += forceAtWorldPoint(d, m.nb - 1, world_point + shift, Vec3(1.0, 2.0, -3.0));
  o.ddq = aba(m, d, q, v, tau, &fext);
  o.hg_aba = d.hg.m;
  o.tau = rnea(m, d, q, v, a);
  o.hg_rnea = d.hg.m;
  o.tau_ext = rnea(m, d, q, v, a, &fext);
  o.M = crba(m, d, q);
  o.Ag = centroidalMomentumMatrix(m, d, q);
  computeCentroidalMomentum(m, d, q, v);
  o.hg_fk = d.hg.m;
  o.rcom = d.rcom;
  o.vcom = d.vcom;
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  frameJacobian(m, d, static_cast<int>(m.frames.size()) - 1);
  o.J = d.J;
  return o;
}

void expectSame(const Outputs& t, const Outputs& o, const std::string& what) {
  EXPECT_LE(rel(t.ddq, o.ddq), kTol) << what << ": ddq";
  EXPECT_LE(rel(t.tau, o.tau), kTol) << what << ": rnea tau";
  EXPECT_LE(rel(t.tau_ext, o.tau_ext), kTol) << what << ": rnea tau with fext";
  EXPECT_LE(rel(t.M, o.M), kTol) << what << ": M";
  EXPECT_LE(rel(t.Ag, o.Ag), kTol) << what << ": A_G";
  EXPECT_LE(rel(t.hg_fk, o.hg_fk), kTol) << what << ": h_G (forwardKinematics)";
  EXPECT_LE(rel(t.hg_aba, o.hg_aba), kTol) << what << ": h_G (aba)";
  EXPECT_LE(rel(t.hg_rnea, o.hg_rnea), kTol) << what << ": h_G (rnea)";
  EXPECT_LE(rel(t.rcom, o.rcom), kTol) << what << ": r_G - origin";
  EXPECT_LE(rel(t.vcom, o.vcom), kTol) << what << ": dr_G/dt";
  EXPECT_LE(rel(t.J, o.J), kTol) << what << ": frame Jacobian";
}

void checkRobot(const std::string& path) {
  SCOPED_TRACE(path);
  const bool floating = path.find("panda") == std::string::npos && path.find("double_pendulum") == std::string::npos;
  Model m = robots::loadUrdf(path, floating);
  std::mt19937_64 rng(20261221);
  VecX q = randomConfiguration(m, rng);
  if (m.floating) q.head<3>() = quantize(Vec3(q.head<3>()));
  const VecX v = randomVector(m.nv, rng), tau = randomVector(m.nv, rng), a = randomVector(m.nv, rng);
  std::vector<Vec3> points(m.nb);
  for (Vec3& p : points) p = Vec3(randomVector(3, rng, 0.2));
  const Vec3 world_point = quantize(Vec3(0.3, -0.1, 0.7));
  Model base = m;
  if (!m.floating) {
    // The mounting: the root joint's placement and the world-welded links.
    Transform X = m.Xtree[0];
    X.p = quantize(X.p);
    base.setJointPlacement(0, X);
    Inertia W = m.worldInertia();
    W.c = quantize(W.c);
    base.setWorldInertia(W);
  }
  const Outputs o = evaluate(base, q, v, tau, a, points, world_point, Vec3::Zero());
  for (double s : kShifts) {
    const Vec3 T = shiftBy(s);
    Model moved = base;
    VecX qt = q;
    if (m.floating) {
      qt.head<3>() += T;
    } else {
      Transform X = base.Xtree[0];
      X.p += T;
      moved.setJointPlacement(0, X);
      if (base.worldInertia().m > 0.0) {
        Inertia W = base.worldInertia();
        W.c += T;
        moved.setWorldInertia(W);
      }
    }
    expectSame(evaluate(moved, qt, v, tau, a, points, world_point, T), o, m.name + " shifted " + std::to_string(s) + " m");
  }
}

TEST(Translation, SharedRobotsAgreeAt1m1km10km) {
  FULCRUM_SKIP_WITHOUT_SHARED();
  for (const std::string& path : sharedUrdfs()) checkRobot(path);
}

TEST(Translation, BundledHumanoidAgreesAt1m1km10km) {
  checkRobot(std::string(FULCRUM_SOURCE_DIR) + "/robots/models/humanoid26.urdf");
}

// The 26-DOF humanoid standing on its soles (8 contact points each side), its
// ground and contact anchors moved with it: one World step from the same
// settled state gives the same velocities, contact forces and F/T readings.
struct Standing {
  std::unique_ptr<sim::World> world;
  sim::SimState state;
};

Standing standing(const Vec3& T, const sim::SimState* from) {
  Model m = robots::loadUrdf(std::string(FULCRUM_SOURCE_DIR) + "/robots/models/humanoid26.urdf", true);
  std::vector<sim::SoleSpec> soles(2);
  soles[0].name = soles[0].frame = "l_sole";
  soles[1].name = soles[1].frame = "r_sole";
  for (auto& s : soles) {
    s.length = 0.10;
    s.width = 0.06;
    s.nx = 4;
    s.ny = 2;
  }
  std::vector<sim::ActuatorSpec> acts;
  for (int j = 0; j < m.njoints; ++j) {
    sim::ActuatorSpec a;
    a.joint = m.joint_names[j];
    a.armature = 0.005;
    a.mode = sim::ActuatorMode::Position;
    acts.push_back(a);
  }
  Standing s;
  s.world = std::make_unique<sim::World>(m, std::make_shared<sim::StaticGround>(Transform(Mat3::Identity(), T)), soles,
                                         acts, sim::WorldConfig{}, std::vector<std::string>{"l_ft", "r_ft"});
  if (from) {
    s.state = *from;
    s.state.q.head<3>() += T;
    s.world->restore(s.state);
    return s;
  }
  // Stand the robot on the floor: the sole midpoint at the origin, slightly sunk.
  VecX q = m.neutral();
  Data d(m);
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  Transform Xs = d.oMf[m.frameIndexOrThrow("l_sole")];
  Xs.p.y() -= 0.045;
  const Transform Xb = Xs.inverse();
  const Quat Qb(Xb.R);
  q.head<3>() = Xb.p - Vec3(0, 0, 1e-4);
  q.segment<4>(3) << Qb.w(), Qb.x(), Qb.y(), Qb.z();
  s.world->reset(q, VecX::Zero(m.nv));
  for (int k = 0; k < 400; ++k) s.world->stepOrThrow();  // 0.1 s: the soles settle, anchors set
  s.state = s.world->save();
  s.state.q.head<3>() = quantize(Vec3(s.state.q.head<3>()));
  s.world->restore(s.state);
  return s;
}

TEST(Translation, HumanoidStandingOnItsSolesAgreesAt1m1km10km) {
  Standing o = standing(Vec3::Zero(), nullptr);
  const sim::SimState start = o.state;
  o.world->stepOrThrow();
  const sim::SimState after = o.world->save();
  ASSERT_GT(o.world->soleWrenches()[0].points_in_contact, 0);
  ASSERT_GT(o.world->soleWrenches()[1].points_in_contact, 0);
  for (double s : kShifts) {
    const Vec3 T = shiftBy(s);
    SCOPED_TRACE("shifted " + std::to_string(s) + " m");
    Standing t = standing(T, &start);
    t.world->stepOrThrow();
    const sim::SimState moved = t.world->save();
    EXPECT_LE(rel(moved.v, after.v), kTol) << "v after the step";
    EXPECT_LE(rel(VecX(moved.q.tail(moved.q.size() - 3)), VecX(after.q.tail(after.q.size() - 3))), kTol)
        << "orientation and joints after the step";
    for (int k = 0; k < 2; ++k) {
      const sim::SoleWrench& a = t.world->soleWrenches()[k];
      const sim::SoleWrench& b = o.world->soleWrenches()[k];
      EXPECT_EQ(a.points_in_contact, b.points_in_contact);
      EXPECT_LE(rel(a.force_world, b.force_world), kTol) << "sole " << k << " force";
      EXPECT_LE(rel(a.wrench_body.m, b.wrench_body.m), kTol) << "sole " << k << " wrench about the foot";
      // The CoP is a world point: it cannot be better than the spacing of doubles at |T|.
      EXPECT_LE((a.cop_world - T - b.cop_world).cwiseAbs().maxCoeff(), 4 * std::ldexp(1.0, -52) * s + 1e-16)
          << "sole " << k << " CoP";
      EXPECT_LE(rel(moved.sensors.ft[k].wrench_sensor.m, after.sensors.ft[k].wrench_sensor.m), kTol)
          << "sole " << k << " F/T reading";
    }
    for (size_t p = 0; p < moved.contact.size(); ++p) {
      EXPECT_EQ(moved.contact[p].status, after.contact[p].status) << "point " << p;
      EXPECT_LE((moved.contact[p].anchor - after.contact[p].anchor).cwiseAbs().maxCoeff(), 1e-15) << "anchor " << p;
    }
  }
}

}  // namespace
}  // namespace fulcrum::test
