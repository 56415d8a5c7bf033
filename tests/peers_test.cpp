// Agreement of Fulcrum with the peer engines (docs/peers.md).
//
// For every engine compiled in (bench/peers), every shared robot it can load
// and the embedded toy robot (tests/data/peers_toy.urdf), fixed and floating
// base, on seeded random canonical states, compare through the common Peer
// interface (canonical coordinates, peer.h):
//   M, forward dynamics (nudot for joint torques), inverse dynamics, CoM,
//   CoM velocity, linear momentum, angular momentum about the CoM, and
//   Fulcrum's centroidal momentum matrix times v against the peer's momentum.
// Metric: rel(a, b) = max|a - b| / max|b| (b = the peer), worst over the
// states. Tolerance 1e-9 for every quantity and engine.
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bench/peers/peer.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

using peers::CanonicalState;
using peers::Peer;

constexpr double kTol = 1e-9;
constexpr int kStates = 10;

uint64_t seedOf(const std::string& s) {  // FNV-1a: the same states everywhere
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

struct Case {
  std::string peer, urdf, robot;
  bool floating;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.peer << " " << c.robot << (c.floating ? " floating" : " fixed");
}

std::string robotName(const std::string& urdf) {
  return std::filesystem::path(urdf).parent_path().filename().string();
}

std::vector<Case> cases(bool shared) {
  std::vector<Case> out;
  std::vector<std::string> urdfs;
  if (shared)
    urdfs = sharedUrdfs();
  else
    urdfs.push_back(testData("peers_toy.urdf"));
  for (const std::string& peer : peers::availablePeers()) {
    // ode: a step-time peer only; mujoco-fused: MuJoCo's own inertia
    // diagonalisation (~1e-8, docs/oracle.md), a speed variant.
    if (peer == "fulcrum" || peer == "ode" || peer == "mujoco-fused") continue;
    for (const std::string& u : urdfs)
      for (bool fl : {false, true}) {
        if (peer == "kdl" && fl) continue;  // KDL: fixed base only
        out.push_back({peer, u, shared ? robotName(u) : "toy", fl});
      }
  }
  return out;
}

std::string caseName(const testing::TestParamInfo<Case>& info) {
  std::string s = info.param.peer + "_" + info.param.robot + (info.param.floating ? "_floating" : "_fixed");
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

struct Maxima {
  std::map<std::string, double> rel;
  void add(const std::string& k, double v) { rel[k] = std::max(rel[k], v); }
};

void runCase(const Case& c) {
  const Model fm = peers::loadFulcrumModel(c.urdf, c.floating);
  const peers::PeerSpec spec = peers::specFor(fm, c.urdf);
  std::string err;
  std::unique_ptr<Peer> ref = peers::makePeer("fulcrum", spec, &err);
  ASSERT_TRUE(ref) << err;
  std::unique_ptr<Peer> peer = peers::makePeer(c.peer, spec, &err);
  if (!peer) GTEST_SKIP() << c.peer << " cannot load " << c.robot << ": " << err;
  ASSERT_EQ(peer->nv(), fm.nv);
  const unsigned caps = peer->capabilities();
  Data fd(fm);

  std::mt19937_64 rng(seedOf(c.robot + c.peer) + (c.floating ? 1 : 0));
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Maxima mx;
  VecX a, b, q, v;
  MatX Mf, Mp;
  for (int s = 0; s < kStates; ++s) {
    const CanonicalState st = peers::randomState(fm, rng);
    ref->setState(st);
    peer->setState(st);
    ref->massMatrix(Mf);
    if (caps & peers::kMassMatrix) {
      peer->massMatrix(Mp);
      mx.add("M", peers::relDiff(Mf, Mp));
    }
    if (caps & peers::kFD) {
      VecX tau = VecX::Zero(fm.nv);
      for (int k = fm.floating ? 6 : 0; k < fm.nv; ++k) tau[k] = 5.0 * Mf(k, k) * U(rng);
      ref->forwardDynamics(tau, a);
      peer->forwardDynamics(tau, b);
      mx.add("fd", peers::relDiff(a, b));
    }
    if (caps & peers::kID) {
      VecX acc(fm.nv);
      for (int k = 0; k < fm.nv; ++k) acc[k] = 2.0 * U(rng);
      ref->inverseDynamics(acc, a);
      peer->inverseDynamics(acc, b);
      mx.add("id", peers::relDiff(a, b));
    }
    if (caps & peers::kCoM) mx.add("com", peers::relDiff(ref->com(), peer->com()));
    if (caps & peers::kCoMVel) mx.add("vcom", peers::relDiff(ref->comVelocity(), peer->comVelocity()));
    if (caps & peers::kLinMom) mx.add("p", peers::relDiff(ref->linearMomentum(), peer->linearMomentum()));
    if (caps & peers::kAngMom) mx.add("L", peers::relDiff(ref->angularMomentum(), peer->angularMomentum()));
    if ((caps & peers::kLinMom) && (caps & peers::kAngMom)) {
      peers::fulcrumFromCanonical(fm, st, q, v);
      const Vec6 h = centroidalMomentumMatrix(fm, fd, q) * v;
      Vec6 hp;
      hp << peer->angularMomentum(), peer->linearMomentum();
      mx.add("Agv", peers::relDiff(h, hp));
    }
  }
  // Same integrator, same trajectory: on a fixed base, Fulcrum, MuJoCo, DART
  // and Bullet all take v+ = v + dt a(q, v), q+ = q + dt v+ (Simbody's
  // semi-explicit Euler is another scheme; floating bases differ in how the
  // orientation is integrated). 100 steps of 1 ms from a seeded state.
  if (!c.floating && (caps & peers::kStep) && (c.peer == "mujoco" || c.peer == "dart" || c.peer == "bullet")) {
    const CanonicalState st = peers::randomState(fm, rng, 1.0);
    ref->setState(st);
    peer->setState(st);
    for (int k = 0; k < 100; ++k) {
      ref->step(1e-3);
      peer->step(1e-3);
    }
    const CanonicalState a1 = ref->state(), b1 = peer->state();
    mx.add("step_q", peers::relDiff(a1.qj, b1.qj));
    mx.add("step_v", peers::relDiff(a1.vj, b1.vj));
  }
  std::string line = "[peers] " + c.peer + " " + c.robot + (c.floating ? " floating" : " fixed");
  for (const auto& [k, val] : mx.rel) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " %s=%.1e", k.c_str(), val);
    line += buf;
    EXPECT_LE(val, kTol) << c.peer << " vs fulcrum, " << c.robot << (c.floating ? " floating" : " fixed")
                         << ": " << k;
  }
  std::printf("%s\n", line.c_str());
  EXPECT_FALSE(mx.rel.empty()) << "nothing compared";
}

class PeerAgreement : public testing::TestWithParam<Case> {};
TEST_P(PeerAgreement, MatchesFulcrum) { runCase(GetParam()); }
INSTANTIATE_TEST_SUITE_P(Toy, PeerAgreement, testing::ValuesIn(cases(false)), caseName);

class PeerAgreementShared : public testing::TestWithParam<Case> {};
TEST_P(PeerAgreementShared, MatchesFulcrum) {
  FULCRUM_SKIP_WITHOUT_SHARED();
  runCase(GetParam());
}
INSTANTIATE_TEST_SUITE_P(Shared, PeerAgreementShared, testing::ValuesIn(cases(true)), caseName);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(PeerAgreementShared);

// Without ../shared the per-robot cases are not generated: say so.
TEST(PeerRobots, SharedRobotsPresent) {
  FULCRUM_SKIP_WITHOUT_SHARED();
  EXPECT_FALSE(sharedUrdfs().empty());
}

// The canonical <-> Fulcrum map round-trips, and nu = T v with T = diag(R, R, 1).
TEST(PeerCanonical, RoundTrip) {
  const Model fm = peers::loadFulcrumModel(testData("peers_toy.urdf"), true);
  std::mt19937_64 rng(7);
  const CanonicalState s = peers::randomState(fm, rng);
  VecX q, v;
  peers::fulcrumFromCanonical(fm, s, q, v);
  const CanonicalState t = peers::canonicalFromFulcrum(fm, q, v);
  EXPECT_LE((t.base_ang_vel - s.base_ang_vel).norm(), 1e-14);
  EXPECT_LE((t.base_lin_vel - s.base_lin_vel).norm(), 1e-14);
  EXPECT_LE((t.base_pos - s.base_pos).norm(), 0.0);
  EXPECT_LE(std::abs(std::abs(t.base_quat.dot(s.base_quat)) - 1.0), 1e-15);
  const Mat3 R = s.base_quat.toRotationMatrix();
  EXPECT_LE((R * v.segment<3>(0) - s.base_ang_vel).norm(), 1e-15);
  EXPECT_LE((R * v.segment<3>(3) - s.base_lin_vel).norm(), 1e-15);
  // The kinetic energy is the same in both coordinates: nu' M_c nu = v' M v.
  std::string err;
  auto f = peers::makePeer("fulcrum", peers::specFor(fm, testData("peers_toy.urdf")), &err);
  ASSERT_TRUE(f) << err;
  f->setState(s);
  MatX Mc;
  f->massMatrix(Mc);
  const VecX nu = peers::nuOf(s, true);
  Data d(fm);
  EXPECT_NEAR(0.5 * nu.dot(Mc * nu), kineticEnergy(fm, d, q, v), 1e-12);
}

}  // namespace
}  // namespace fulcrum::test
