// Identities between the algorithms on random states of every shared robot
// and of generated random trees (fixed and floating base).
#include <random>

#include "bench/engine_hooks.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

struct Case {
  std::string name;
  Model model;
};

std::vector<Case> allCases(bool floating) {
  std::vector<Case> cases;
  for (const std::string& path : sharedUrdfs()) cases.push_back({path, robots::loadUrdf(path, floating)});
  std::mt19937_64 rng(floating ? 17 : 7);
  for (int n : {2, 5, 12, 40}) {
    for (int rep = 0; rep < 2; ++rep) cases.push_back({"random_tree_" + std::to_string(n), randomTree(n, rng, floating)});
  }
  return cases;
}

constexpr int kSamples = 10;

class Identities : public ::testing::TestWithParam<bool> {};

// ABA equals solving the CRBA/RNEA system, and the sparse LTDL solve equals it too.
TEST_P(Identities, AbaMatchesCrbaSolveAndLtdl) {
  const bool floating = GetParam();
  for (const Case& c : allCases(floating)) {
    const Model& m = c.model;
    Data d(m);
    std::mt19937_64 rng(42);
    for (int s = 0; s < kSamples; ++s) {
      const VecX q = randomConfiguration(m, rng), v = randomVector(m.nv, rng), tau = randomVector(m.nv, rng, 5.0);
      const VecX qdd = aba(m, d, q, v, tau);
      crba(m, d, q);
      const MatX M = d.M;
      nonLinearEffects(m, d, q, v);
      // Floating: the free-flyer gets no torque, so solve with tau_base = 0.
      VecX bb = tau;
      if (floating) bb.head<6>().setZero();
      bb -= d.tau;
      const VecX x = M.llt().solve(bb);
      EXPECT_LE(relDiff(qdd, x), 1e-10) << c.name << " sample " << s;
      d.M = M;
      factorLTDL(m, d);
      VecX y = bb;
      solveLTDL(m, d, y);
      EXPECT_LE(relDiff(y, x), 1e-10) << c.name << " sample " << s;
    }
  }
}

// RNEA(q, v, ABA(q, v, tau)) = tau (free-flyer wrench zero).
TEST_P(Identities, RneaInvertsAba) {
  const bool floating = GetParam();
  for (const Case& c : allCases(floating)) {
    const Model& m = c.model;
    Data d(m);
    std::mt19937_64 rng(43);
    for (int s = 0; s < kSamples; ++s) {
      const VecX q = randomConfiguration(m, rng), v = randomVector(m.nv, rng);
      VecX tau = randomVector(m.nv, rng, 5.0);
      if (floating) tau.head<6>().setZero();
      std::vector<Force> fext(m.nb);
      for (int i = 0; i < m.nb; ++i) fext[i] = Force(randomVector(6, rng));
      const VecX qdd = aba(m, d, q, v, tau, &fext);
      const VecX t2 = rnea(m, d, q, v, qdd, &fext);
      EXPECT_LE(relDiff(t2, tau), 1e-10) << c.name << " sample " << s;
    }
  }
}

// M is symmetric positive definite and equals the RNEA columns M e_k.
TEST_P(Identities, MassMatrixSymmetricPositiveDefiniteAndMatchesRnea) {
  const bool floating = GetParam();
  for (const Case& c : allCases(floating)) {
    Model m = c.model;
    m.gravity.setZero();
    Data d(m);
    std::mt19937_64 rng(44);
    const VecX q = randomConfiguration(m, rng);
    const VecX zero = VecX::Zero(m.nv);
    crba(m, d, q);
    const MatX M = d.M;
    EXPECT_EQ((M - M.transpose()).cwiseAbs().maxCoeff(), 0.0) << c.name;
    Eigen::LLT<MatX> llt(M);
    EXPECT_EQ(llt.info(), Eigen::Success) << c.name;
    for (int k = 0; k < m.nv; ++k) {
      VecX e = zero;
      e[k] = 1.0;
      const VecX col = rnea(m, d, q, zero, e);
      EXPECT_LE(relDiff(col, VecX(M.col(k))), 1e-12) << c.name << " column " << k;
    }
  }
}

// Power balance without gravity, fixed base: dKE/dt = v . (tau - damping v), with
// dKE/dt = v^T M qdd + 1/2 v^T (dM/dt) v and dM/dt by central differences along v.
TEST(Laws, PowerBalanceFixedBase) {
  for (Case& c : allCases(false)) {
    Model& m = c.model;
    m.gravity.setZero();
    Data d(m);
    std::mt19937_64 rng(45);
    for (int s = 0; s < 4; ++s) {
      const VecX q = randomConfiguration(m, rng), v = randomVector(m.nv, rng), tau = randomVector(m.nv, rng, 3.0);
      const VecX qdd = aba(m, d, q, v, tau);
      const double h = 1e-6;
      const MatX Mp = crba(m, d, q + h * v);
      const MatX Mm = crba(m, d, q - h * v);
      const MatX M = crba(m, d, q);
      const double dke = v.dot(M * qdd) + 0.5 * v.dot((Mp - Mm) * v) / (2 * h);
      VecX damp(m.nv);
      for (int k = 0; k < m.nv; ++k) damp[k] = m.damping[k] * v[k];
      const double power = v.dot(tau - damp);
      EXPECT_NEAR(dke, power, 1e-7 * std::max(1.0, std::abs(power))) << c.name;
      // And kineticEnergy agrees with 1/2 v^T M v.
      EXPECT_NEAR(kineticEnergy(m, d, q, v), 0.5 * v.dot(M * v), 1e-12 * std::max(1.0, v.dot(M * v))) << c.name;
    }
  }
}

// Finite differences: frame velocities, CoM velocity, momentum and the Jacobian.
TEST_P(Identities, FiniteDifferenceKinematics) {
  const bool floating = GetParam();
  for (const Case& c : allCases(floating)) {
    const Model& m = c.model;
    Data d(m), dp(m), dm(m);
    std::mt19937_64 rng(46);
    const VecX q = randomConfiguration(m, rng), v = randomVector(m.nv, rng);
    const double h = 1e-6;
    forwardKinematics(m, d, q, v);
    updateFramePlacements(m, d);
    forwardKinematics(m, dp, integrate(m, q, v, h));
    updateFramePlacements(m, dp);
    forwardKinematics(m, dm, integrate(m, q, v, -h));
    updateFramePlacements(m, dm);
    for (int f = 0; f < static_cast<int>(m.frames.size()); ++f) {
      const Motion V = frameVelocityWorldAligned(m, d, f);
      const Vec3 dp_fd = (dp.oMf[f].p - dm.oMf[f].p) / (2 * h);
      const Mat3 dR = (dp.oMf[f].R - dm.oMf[f].R) / (2 * h);
      const Mat3 W = dR * d.oMf[f].R.transpose();
      const Vec3 w_fd(W(2, 1), W(0, 2), W(1, 0));
      EXPECT_LE((dp_fd - V.lin()).norm(), 1e-6 * std::max(1.0, V.lin().norm())) << c.name << " " << m.frames[f].name;
      EXPECT_LE((w_fd - V.ang()).norm(), 1e-6 * std::max(1.0, V.ang().norm())) << c.name << " " << m.frames[f].name;
      frameJacobian(m, d, f);
      const Vec6 Jv = d.J * v;
      EXPECT_LE((Jv - V.m).norm(), 1e-12 * std::max(1.0, V.m.norm())) << c.name << " " << m.frames[f].name;
    }
    const Vec3 vcom_fd = (dp.com - dm.com) / (2 * h);
    EXPECT_LE((vcom_fd - d.vcom).norm(), 1e-6 * std::max(1.0, d.vcom.norm())) << c.name;
    EXPECT_LE((d.hg.lin() - d.mass * d.vcom).norm(), 1e-12 * std::max(1.0, d.hg.lin().norm())) << c.name;
    // Centroidal momentum matrix.
    centroidalMomentumMatrix(m, dp, q);
    const Vec6 Agv = dp.Ag * v;
    EXPECT_LE((Agv - d.hg.m).norm(), 1e-11 * std::max(1.0, d.hg.m.norm())) << c.name;
  }
}

// The in-pass centroidal quantities (FK, RNEA, ABA) equal the from-scratch eq. 13 sum.
TEST_P(Identities, InPassCentroidalMatchesFromScratch) {
  const bool floating = GetParam();
  for (const Case& c : allCases(floating)) {
    const Model& m = c.model;
    Data d(m), ref(m);
    std::mt19937_64 rng(47);
    for (int s = 0; s < kSamples; ++s) {
      const VecX q = randomConfiguration(m, rng), v = randomVector(m.nv, rng), tau = randomVector(m.nv, rng);
      computeCentroidalMomentum(m, ref, q, v);
      const double scale = std::max(1.0, ref.hg.m.cwiseAbs().maxCoeff());
      auto check = [&](const char* what) {
        EXPECT_LE((d.com - ref.com).cwiseAbs().maxCoeff(), 1e-12) << c.name << " " << what;
        EXPECT_LE((d.vcom - ref.vcom).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, ref.vcom.norm())) << c.name;
        EXPECT_LE((d.hg.m - ref.hg.m).cwiseAbs().maxCoeff(), 1e-12 * scale) << c.name << " " << what;
        EXPECT_LE((d.hO.m - ref.hO.m).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, ref.hO.m.norm())) << c.name;
      };
      aba(m, d, q, v, tau);
      check("aba");
      rnea(m, d, q, v, tau);
      check("rnea");
      forwardKinematics(m, d, q, v);
      check("fk");
      // Angular momentum about a point, consistent with the CoM one.
      const Vec3 p(0.3, -0.2, 0.1);
      const Vec3 Lp = angularMomentumAbout(d, p);
      const Vec3 expect = ref.hg.ang() + (ref.com - p).cross(ref.hg.lin());
      EXPECT_LE((Lp - expect).norm(), 1e-12 * scale) << c.name;
    }
  }
}

// Momentum law for a floating robot under gravity with internal torques only:
// d(linear momentum)/dt = m g and the angular momentum about the CoM is constant.
TEST(Laws, MomentumLawFloating) {
  for (const Case& c : allCases(true)) {
    const Model& m = c.model;
    Data d(m), dp(m), dm(m);
    std::mt19937_64 rng(48);
    for (int s = 0; s < 4; ++s) {
      const VecX q = randomConfiguration(m, rng), v = randomVector(m.nv, rng);
      VecX tau = randomVector(m.nv, rng, 3.0);
      tau.head<6>().setZero();
      const VecX qdd = aba(m, d, q, v, tau);
      const double h = 1e-5;
      forwardKinematics(m, dp, integrate(m, q, v, h), v + h * qdd);
      forwardKinematics(m, dm, integrate(m, q, v, -h), v - h * qdd);
      const Vec6 dhg = (dp.hg.m - dm.hg.m) / (2 * h);
      const double scale = std::max(1.0, (m.totalMass() * m.gravity).norm());
      EXPECT_LE((dhg.tail<3>() - m.totalMass() * m.gravity).norm(), 1e-5 * scale) << c.name;
      EXPECT_LE(dhg.head<3>().norm(), 1e-5 * scale) << c.name;
    }
  }
}

// Energy: potential energy is -m g . r_G; kinetic energy is 1/2 v^T M v.
TEST_P(Identities, EnergiesMatchDefinitions) {
  const bool floating = GetParam();
  for (const Case& c : allCases(floating)) {
    const Model& m = c.model;
    Data d(m);
    std::mt19937_64 rng(49);
    const VecX q = randomConfiguration(m, rng), v = randomVector(m.nv, rng);
    crba(m, d, q);
    const double ke_ref = 0.5 * v.dot(d.M * v);
    EXPECT_NEAR(kineticEnergy(m, d, q, v), ke_ref, 1e-12 * std::max(1.0, ke_ref)) << c.name;
    const Vec3 com = centerOfMass(m, d, q);
    EXPECT_NEAR(potentialEnergy(m, d, q), -m.totalMass() * m.gravity.dot(com), 1e-12) << c.name;
  }
}

// The benchmarks' measurement hooks (bench/engine_hooks.h) do the same work as
// the algorithms minus the centroidal part: the same torques, poses and
// velocities, bit for bit, so what they time is what the algorithms do.
TEST_P(Identities, MeasurementHooksMatchTheAlgorithmsBitForBit) {
  const bool floating = GetParam();
  for (const Case& c : allCases(floating)) {
    const Model& m = c.model;
    Data d(m), e(m);
    std::mt19937_64 rng(5);
    for (int s = 0; s < 3; ++s) {
      const VecX q = randomConfiguration(m, rng), v = randomVector(m.nv, rng), a = randomVector(m.nv, rng);
      const VecX tau = rnea(m, d, q, v, a);
      const VecX tau2 = detail::rneaWithoutCentroidal(m, e, q, v, a);
      EXPECT_EQ(tau, tau2) << c.name;
      forwardKinematics(m, d, q, v);
      detail::forwardKinematicsWithoutMomentum(m, e, q, v);
      for (int i = 0; i < m.nb; ++i) {
        EXPECT_EQ(d.oMi[i].R, e.oMi[i].R) << c.name << " body " << i;
        EXPECT_EQ(d.oMi[i].p, e.oMi[i].p) << c.name << " body " << i;
        EXPECT_EQ(d.v[i].m, e.v[i].m) << c.name << " body " << i;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Base, Identities, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "floating" : "fixed"; });

}  // namespace
}  // namespace fulcrum::test
