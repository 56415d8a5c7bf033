// Closed-form cases: single pendulum, planar double pendulum, free rigid body.
#include <cmath>
#include <random>

#include "test_util.h"

namespace fulcrum::test {
namespace {

constexpr double g0 = 9.81;

// A rod of mass m, CoM at distance lc from the pivot along -z, rotating about y.
TEST(Analytic, SinglePendulum) {
  const double m = 1.7, lc = 0.45, Icy = 0.031;
  ModelBuilder b("pendulum");
  b.addRoot("base", Inertia::Zero(), false);
  ModelBuilder::JointSpec j;
  j.name = "hinge";
  j.axis = Vec3::UnitY();
  b.addLink("base", j, "rod", Inertia(m, Vec3(0, 0, -lc), Vec3(0.02, Icy, 0.012).asDiagonal()));
  const Model model = b.build();
  Data d(model);
  for (double q0 : {-2.0, -0.3, 0.0, 0.7, 1.9}) {
    VecX q(1), v(1), tau(1);
    q << q0;
    v << 0.8;
    tau << 0.25;
    const double I = Icy + m * lc * lc;
    // Gravity torque about +y of the CoM at (-lc sin q, 0, -lc cos q): -m g lc sin q.
    const double expected = (tau[0] - m * g0 * lc * std::sin(q0)) / I;
    EXPECT_NEAR(aba(model, d, q, v, tau)[0], expected, 1e-13);
    EXPECT_NEAR(generalizedGravity(model, d, q)[0], m * g0 * lc * std::sin(q0), 1e-13);
    EXPECT_NEAR(crba(model, d, q)(0, 0), I, 1e-14);
    EXPECT_NEAR(kineticEnergy(model, d, q, v), 0.5 * I * 0.64, 1e-14);
    EXPECT_NEAR(potentialEnergy(model, d, q), -m * g0 * lc * std::cos(q0), 1e-13);
  }
}

// Planar double pendulum in the x-y plane, joint axes z, gravity -y, links along
// x at q = 0 (the textbook form, e.g. Spong, Hutchinson & Vidyasagar §7.3).
TEST(Analytic, PlanarDoublePendulum) {
  const double m1 = 1.3, m2 = 0.8, l1 = 0.6, lc1 = 0.25, lc2 = 0.35, I1 = 0.04, I2 = 0.021;
  ModelBuilder b("double_pendulum");
  b.setGravity(Vec3(0, -g0, 0));
  b.addRoot("base", Inertia(2.0, Vec3::Zero(), Mat3::Identity() * 0.1), false);
  ModelBuilder::JointSpec j1;
  j1.name = "shoulder";
  j1.axis = Vec3::UnitZ();
  b.addLink("base", j1, "upper", Inertia(m1, Vec3(lc1, 0, 0), Vec3(0.01, 0.03, I1).asDiagonal()));
  ModelBuilder::JointSpec j2;
  j2.name = "elbow";
  j2.axis = Vec3::UnitZ();
  j2.placement = Transform(Mat3::Identity(), Vec3(l1, 0, 0));
  b.addLink("upper", j2, "lower", Inertia(m2, Vec3(lc2, 0, 0), Vec3(0.005, 0.02, I2).asDiagonal()));
  const Model model = b.build();
  Data d(model);
  std::mt19937_64 rng(3);
  for (int s = 0; s < 20; ++s) {
    const VecX q = randomVector(2, rng, 3.0), v = randomVector(2, rng, 2.0), tau = randomVector(2, rng, 2.0);
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    Eigen::Matrix2d M;
    M(0, 0) = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + I1 + I2;
    M(0, 1) = M(1, 0) = m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2;
    M(1, 1) = m2 * lc2 * lc2 + I2;
    const double hh = -m2 * l1 * lc2 * s2;
    Eigen::Vector2d Cv(hh * (2 * v[0] * v[1] + v[1] * v[1]), -hh * v[0] * v[0]);
    Eigen::Vector2d G((m1 * lc1 + m2 * l1) * g0 * std::cos(q[0]) + m2 * lc2 * g0 * std::cos(q[0] + q[1]),
                      m2 * lc2 * g0 * std::cos(q[0] + q[1]));
    const Eigen::Vector2d qdd = M.inverse() * (Eigen::Vector2d(tau[0], tau[1]) - Cv - G);
    EXPECT_LE((crba(model, d, q) - M).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LE((nonLinearEffects(model, d, q, v) - (Cv + G)).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LE((generalizedGravity(model, d, q) - G).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LE((aba(model, d, q, v, tau) - qdd).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// A free rigid body in zero gravity: Euler's equations, constant momentum.
TEST(Analytic, FreeRigidBodyEuler) {
  const Vec3 Id(0.3, 0.5, 0.7);
  const double mass = 2.5;
  ModelBuilder b("brick");
  b.setGravity(Vec3::Zero());
  b.addRoot("brick", Inertia(mass, Vec3::Zero(), Id.asDiagonal()), true);
  const Model model = b.build();
  Data d(model);
  std::mt19937_64 rng(5);
  for (int s = 0; s < 10; ++s) {
    const VecX q = randomConfiguration(model, rng), v = randomVector(6, rng, 2.0);
    const VecX tau = VecX::Zero(6);
    const VecX a = aba(model, d, q, v, tau);
    const Vec3 w = v.head<3>(), vb = v.tail<3>();
    // Euler: I dw/dt + w x I w = 0 (body frame, CoM at the origin).
    const Vec3 dw = -(w.cross(Id.asDiagonal() * w)).cwiseQuotient(Id);
    EXPECT_LE((a.head<3>() - dw).norm(), 1e-13);
    // Origin (= CoM) velocity constant in world: d/dt(R v_B) = R (dv_B + w x v_B) = 0.
    EXPECT_LE((a.tail<3>() + w.cross(vb)).norm(), 1e-13);
  }
  // Integrate with classical RK4 (quaternion as a 4-vector ODE, renormalised)
  // and check that momentum and energy are conserved.
  VecX q = model.neutral(), v(6);
  v << 0.3, 2.0, 0.1, 0.4, -0.2, 0.1;  // near the intermediate axis: tumbling
  forwardKinematics(model, d, q, v);
  const Vec6 h0 = d.hO.m;
  const double ke0 = kineticEnergy(model, d, q, v);
  const double dt = 1e-3;
  // x = [p (3), quat wxyz (4), w_B (3), v_B (3)].
  auto deriv = [&](const VecX& x) {
    VecX qq = x.head<7>(), vv = x.tail<6>();
    const Quat Q = Quat(qq[3], qq[4], qq[5], qq[6]).normalized();
    const VecX acc = aba(model, d, qq, vv, VecX::Zero(6));
    const Quat dQ = Q * Quat(0.0, vv[0], vv[1], vv[2]);
    VecX dx(13);
    dx.head<3>() = Q.toRotationMatrix() * vv.tail<3>();
    dx.segment<4>(3) << 0.5 * dQ.w(), 0.5 * dQ.x(), 0.5 * dQ.y(), 0.5 * dQ.z();
    dx.tail<6>() = acc;
    return dx;
  };
  VecX x(13);
  x << q, v;
  for (int k = 0; k < 2000; ++k) {
    const VecX k1 = deriv(x), k2 = deriv(x + 0.5 * dt * k1), k3 = deriv(x + 0.5 * dt * k2), k4 = deriv(x + dt * k3);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    x.segment<4>(3).normalize();
  }
  q = x.head<7>();
  v = x.tail<6>();
  forwardKinematics(model, d, q, v);
  EXPECT_LE((d.hO.m - h0).norm(), 1e-9 * h0.norm());
  EXPECT_NEAR(kineticEnergy(model, d, q, v), ke0, 1e-9 * ke0);
}

}  // namespace
}  // namespace fulcrum::test
