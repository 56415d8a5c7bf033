// MuJoCo as an independent oracle (docs/oracle.md).
//
// For every shared robot, MuJoCo imports the URDF with its own parser (visuals
// and collisions stripped, no fusing of static bodies, inertias written back
// exactly, damping/armature/limits/contacts off) and Fulcrum loads the same
// file. On seeded random states we compare, in Fulcrum's conventions:
//   M (crba vs mj_fullM), bias (nonLinearEffects vs qfrc_bias), forward
//   dynamics with joint torques and external forces (aba vs qacc), inverse
//   dynamics (rnea vs mj_inverse), body poses (frames vs xpos/xmat), CoM
//   (subtree_com[0]), centroidal momentum (hg in-pass, computeCentroidalMomentum
//   and Ag v vs subtree_linvel/subtree_angmom of the world body).
// Metric: rel(a, b) = max|a - b| / max|b| with b = MuJoCo (pure relative
// infinity-norm error; b is never zero here). Tolerance: kTol below.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "bench/peers/mujoco_adapter.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

using oracle::MujocoModel;
using oracle::MujocoResult;
using oracle::StateMap;

// Every quantity must agree to this relative error (see docs/oracle.md).
constexpr double kTol = 1e-9;
constexpr int kStates = 25;

double rel(const MatX& a, const MatX& b) {
  const double den = b.cwiseAbs().maxCoeff();
  const double num = (a - b).cwiseAbs().maxCoeff();
  return num / (den > 0.0 ? den : 1.0);
}

struct Maxima {
  double M = 0, bias = 0, gravity = 0, coriolis = 0, ddq = 0, tau_inv = 0;
  double com = 0, hg = 0, hg_scratch = 0, Agv = 0;
  double frame_p = 0, frame_R = 0;  // absolute: metres, rotation-matrix entries
  double mass = 0;
  // Informational (not asserted): MuJoCo's own diagonalisation of the URDF
  // tensors vs the exact one, and the M difference it would cause.
  double inertia_diag = 0, M_mj_own_inertia = 0;
  double cond_M = 0;  // largest condition number of M met (explains the ddq digits)
  int states = 0;
};

uint64_t seedOf(const std::string& s) {  // FNV-1a: stable across runs and platforms
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

// Runs the whole comparison; records failures with EXPECT and returns the maxima.
Maxima compare(const std::string& path, bool floating, std::string* skip_reason) {
  Maxima mx;
  std::string err;
  std::unique_ptr<MujocoModel> mj = MujocoModel::loadUrdf(path, floating, &err);
  if (!mj) {
    *skip_reason = err;
    return mx;
  }
  std::unique_ptr<MujocoModel> mj_own = MujocoModel::loadUrdf(path, floating, &err);
  if (!mj_own) {
    ADD_FAILURE() << "second load failed: " << err;
    return mx;
  }
  mj->neutralize();
  mj_own->neutralize();
  mx.inertia_diag = mj->writeExactInertias(path);

  const Model raw = robots::loadUrdfFile(path, robots::UrdfOptions{floating}).model;
  // Fulcrum without the passive terms MuJoCo is told to ignore.
  Model fm = raw;
  std::fill(fm.damping.begin(), fm.damping.end(), 0.0);
  std::fill(fm.armature.begin(), fm.armature.end(), 0.0);
  Data fd(fm);
  const StateMap map(fm, *mj);

  for (int k = 0; k < 3; ++k) EXPECT_EQ(mj->m->opt.gravity[k], fm.gravity[k]) << path;
  // Both parsers read the same <dynamics damping>: identical numbers, joint by joint.
  for (int k = 0; k < mj->m->nv; ++k)
    EXPECT_EQ(raw.damping[map.fulcrumDofOfMujocoDof()[k]], mj->urdf_damping[k]) << path << " dof " << k;

  // Seeded by the robot's name: the same states wherever the files live.
  std::mt19937_64 rng(seedOf(fm.name) + (floating ? 1 : 0));
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const VecX zero = VecX::Zero(fm.nv);
  for (int s = 0; s < kStates; ++s) {
    const VecX q = randomConfiguration(fm, rng);
    const VecX v = randomVector(fm.nv, rng, 2.0);
    // Torques scaled by diag(M) so that every dof sees O(1) accelerations,
    // even the milligram finger links of NAO.
    crba(fm, fd, q);
    const VecX Md = fd.M.diagonal();
    VecX tau = VecX::Zero(fm.nv), a = VecX::Zero(fm.nv);
    for (int k = 0; k < fm.nv; ++k) {
      tau[k] = 5.0 * Md[k] * U(rng);
      a[k] = 2.0 * U(rng);
    }
    std::vector<Force> fext(fm.nb);
    for (int b = 0; b < fm.nb; ++b) {
      const double mb = fm.inertia[b].m;
      fext[b] = Force(Vec3(mb * U(rng), mb * U(rng), mb * U(rng)),
                      Vec3(5 * mb * U(rng), 5 * mb * U(rng), 5 * mb * U(rng)));
    }

    const MujocoResult r = oracle::evaluateMujoco(fm, map, *mj, q, v, tau, &fext, a);
    const MujocoResult r0 = oracle::evaluateMujoco(fm, map, *mj, q, zero, zero, nullptr, zero);
    const MujocoResult rown = oracle::evaluateMujoco(fm, map, *mj_own, q, zero, zero, nullptr, zero);

    const MatX M = crba(fm, fd, q);
    mx.M = std::max(mx.M, rel(M, r.M));
    mx.M_mj_own_inertia = std::max(mx.M_mj_own_inertia, rel(M, rown.M));
    {
      const Eigen::SelfAdjointEigenSolver<MatX> es(M, Eigen::EigenvaluesOnly);
      mx.cond_M = std::max(mx.cond_M, es.eigenvalues().maxCoeff() / es.eigenvalues().minCoeff());
    }
    const VecX b = nonLinearEffects(fm, fd, q, v);
    mx.bias = std::max(mx.bias, rel(b, r.bias));
    const VecX g = generalizedGravity(fm, fd, q);
    mx.gravity = std::max(mx.gravity, rel(g, r0.bias));
    mx.coriolis = std::max(mx.coriolis, rel(VecX(b - g), VecX(r.bias - r0.bias)));
    const VecX tinv = rnea(fm, fd, q, v, a);
    mx.tau_inv = std::max(mx.tau_inv, rel(tinv, r.tau_inv));

    const VecX ddq = aba(fm, fd, q, v, tau, &fext);
    mx.ddq = std::max(mx.ddq, rel(ddq, r.ddq));
    Vec6 hg_mj;
    hg_mj << r.ang_mom, r.lin_mom;
    mx.hg = std::max(mx.hg, rel(fd.hg.m, hg_mj));  // in-pass (aba)
    mx.com = std::max(mx.com, rel(fd.com, r.com));

    computeCentroidalMomentum(fm, fd, q, v);
    mx.hg_scratch = std::max(mx.hg_scratch, rel(fd.hg.m, hg_mj));
    mx.com = std::max(mx.com, rel(fd.com, r.com));
    const Vec6 Agv = centroidalMomentumMatrix(fm, fd, q) * v;
    mx.Agv = std::max(mx.Agv, rel(Agv, hg_mj));

    forwardKinematics(fm, fd, q);
    updateFramePlacements(fm, fd);
    for (size_t i = 0; i < r.body_names.size(); ++i) {
      const int f = fm.frameIndex(r.body_names[i]);
      if (f < 0) {
        ADD_FAILURE() << path << ": MuJoCo body '" << r.body_names[i] << "' is no Fulcrum frame";
        continue;
      }
      mx.frame_p = std::max(mx.frame_p, (fd.oMf[f].p - r.body_pose[i].p).cwiseAbs().maxCoeff());
      mx.frame_R = std::max(mx.frame_R, (fd.oMf[f].R - r.body_pose[i].R).cwiseAbs().maxCoeff());
    }
    mx.mass = std::abs(fm.totalMass() - r.mass) / r.mass;
    ++mx.states;
  }
  return mx;
}

void report(const std::string& name, bool floating, const Maxima& m) {
  std::printf(
      "[oracle] %-16s %-8s states=%d M=%.1e bias=%.1e gravity=%.1e coriolis=%.1e ddq=%.1e "
      "rnea=%.1e com=%.1e hg=%.1e hg_scratch=%.1e Agv=%.1e frame_p=%.1e frame_R=%.1e mass=%.1e | "
      "mj_inertia_diag=%.1e M_mj_own_inertia=%.1e cond_M=%.1e\n",
      name.c_str(), floating ? "floating" : "fixed", m.states, m.M, m.bias, m.gravity, m.coriolis,
      m.ddq, m.tau_inv, m.com, m.hg, m.hg_scratch, m.Agv, m.frame_p, m.frame_R, m.mass,
      m.inertia_diag, m.M_mj_own_inertia, m.cond_M);
  std::fflush(stdout);
}

void expectWithinTolerance(const std::string& what, const Maxima& m) {
  EXPECT_EQ(m.states, kStates) << what;
  EXPECT_LE(m.M, kTol) << what << ": mass matrix";
  EXPECT_LE(m.bias, kTol) << what << ": bias forces";
  EXPECT_LE(m.gravity, kTol) << what << ": gravity forces";
  EXPECT_LE(m.coriolis, kTol) << what << ": Coriolis/centrifugal forces";
  EXPECT_LE(m.ddq, kTol) << what << ": forward dynamics";
  EXPECT_LE(m.tau_inv, kTol) << what << ": inverse dynamics";
  EXPECT_LE(m.com, kTol) << what << ": centre of mass";
  EXPECT_LE(m.hg, kTol) << what << ": centroidal momentum (in-pass)";
  EXPECT_LE(m.hg_scratch, kTol) << what << ": centroidal momentum (from scratch)";
  EXPECT_LE(m.Agv, kTol) << what << ": Ag v";
  EXPECT_LE(m.frame_p, kTol) << what << ": frame positions [m]";
  EXPECT_LE(m.frame_R, kTol) << what << ": frame orientations";
  EXPECT_LE(m.mass, 1e-14) << what << ": total mass";
}

std::string robotName(const std::string& path) {
  return std::filesystem::path(path).parent_path().filename().string();
}

// ---------------------------------------------------------------------------
// A small self-contained robot, so the oracle runs without ../shared/robots:
// rotated joint frames and inertial frames, a full inertia tensor, a tilted
// non-unit axis, a welded link, a prismatic joint, a milligram moving link
// carrying a massive child, a massless welded tip, and a <visual> with a
// missing mesh. (A massless *moving* link is refused by MuJoCo, see below.)
const char* kToyUrdf = R"(<?xml version="1.0"?>
<robot name="oracle_toy">
  <!-- <link name="commented_out"/> -->
  <link name="base">
    <inertial><origin xyz="0.01 -0.02 0.03" rpy="0.1 0.2 0.3"/><mass value="2.0"/>
      <inertia ixx="0.03" ixy="0.001" ixz="-0.002" iyy="0.04" iyz="0.003" izz="0.05"/></inertial>
    <visual><geometry><mesh filename="package://nowhere/base.stl"/></geometry></visual>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0.1 0.0 0.2" rpy="0.3 -0.2 0.5"/><axis xyz="0.3 0.4 0.9"/>
    <limit lower="-0.5" upper="0.5" effort="10" velocity="1"/><dynamics damping="0.7"/>
  </joint>
  <link name="l1">
    <inertial><origin xyz="0.0 0.05 0.1" rpy="-0.4 0.3 0.2"/><mass value="1.2"/>
      <inertia ixx="0.012" ixy="-0.0005" ixz="0.0007" iyy="0.009" iyz="0.0004" izz="0.006"/></inertial>
  </link>
  <joint name="weld" type="fixed">
    <parent link="l1"/><child link="l1b"/><origin xyz="0.0 0.1 0.05" rpy="0.0 0.4 0.0"/>
  </joint>
  <link name="l1b">
    <inertial><origin xyz="0.02 0 0"/><mass value="0.4"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0025"/></inertial>
  </link>
  <joint name="j2" type="prismatic">
    <parent link="l1b"/><child link="l2"/>
    <origin xyz="0.0 0.0 0.15" rpy="0.1 0.0 -0.3"/><axis xyz="0 1 1"/>
    <limit lower="-0.1" upper="0.1" effort="10" velocity="1"/>
  </joint>
  <link name="l2">
    <inertial><origin xyz="0.03 0.0 -0.02"/><mass value="0.8"/>
      <inertia ixx="0.004" ixy="0.0002" ixz="0" iyy="0.003" iyz="0" izz="0.002"/></inertial>
  </link>
  <joint name="j3" type="continuous">
    <parent link="base"/><child link="l3"/>
    <origin xyz="-0.1 0.05 0.0" rpy="1.0 0.0 0.0"/><axis xyz="1 0 0"/>
  </joint>
  <link name="l3">
    <inertial><mass value="1e-6"/><inertia ixx="1e-10" ixy="0" ixz="0" iyy="1e-10" iyz="0" izz="1e-10"/></inertial>
  </link>
  <joint name="j4" type="revolute">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0.0 0.2 0.0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="l4">
    <inertial><origin xyz="0.05 0.05 0.0" rpy="0.5 0.5 0.5"/><mass value="0.6"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="0.0002" iyy="0.003" iyz="-0.0001" izz="0.0035"/></inertial>
  </link>
  <joint name="tip_joint" type="fixed">
    <parent link="l4"/><child link="tip"/><origin xyz="0.1 0 0" rpy="0 0 0.2"/><axis xyz="0 0 0"/>
  </joint>
  <link name="tip"/>
</robot>
)";

// The toy URDF in a temporary file, removed again at scope exit. One file per
// process: ctest may run the tests of this binary in parallel.
struct ToyFile {
  std::filesystem::path path = std::filesystem::temp_directory_path() /
                               ("fulcrum_oracle_toy_" + std::to_string(::getpid()) + ".urdf");
  ToyFile() { std::ofstream(path) << kToyUrdf; }
  ~ToyFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
  std::string str() const { return path.string(); }
};

TEST(OracleMujocoAdapter, PreparedUrdfDropsGeometryAndAddsCompilerOptions) {
  oracle::MujocoUrdfOptions opt;
  opt.floating = true;
  opt.root_link = "base";
  const std::string s = oracle::urdfForMujoco(kToyUrdf, opt);
  EXPECT_EQ(s.find("<visual"), std::string::npos);
  EXPECT_EQ(s.find("<collision"), std::string::npos);
  EXPECT_EQ(s.find("commented_out"), std::string::npos);
  EXPECT_NE(s.find("fusestatic=\"false\""), std::string::npos);
  EXPECT_NE(s.find("<link name=\"world\"/>"), std::string::npos);
  EXPECT_NE(s.find("type=\"floating\""), std::string::npos);
  EXPECT_NE(s.find("<link name=\"tip\"/>"), std::string::npos);  // self-closing links survive
  EXPECT_THROW(oracle::urdfForMujoco("<robot name=\"x\"><visual>", {}), std::runtime_error);
}

// MuJoCo 2.2.2 refuses a moving body with no mass of its own or welded to it,
// even when a child on a movable joint has mass; Fulcrum accepts it. None of
// the shared robots has one (their links without <inertial> hang on fixed
// joints or carry a welded massive link), so no robot is skipped for it.
TEST(OracleMujocoAdapter, MujocoRefusesMasslessMovingLink) {
  std::string urdf = kToyUrdf;
  const std::string l3 = "<link name=\"l3\">";
  const size_t a = urdf.find(l3), b = urdf.find("</link>", a);
  ASSERT_NE(a, std::string::npos);
  urdf.replace(a, b + 7 - a, "<link name=\"l3\"/>");
  const auto p = std::filesystem::temp_directory_path() /
                 ("fulcrum_oracle_massless_" + std::to_string(::getpid()) + ".urdf");
  std::ofstream(p) << urdf;
  std::string err;
  EXPECT_FALSE(MujocoModel::loadUrdf(p.string(), false, &err));
  EXPECT_NE(err.find("mass and inertia of moving bodies"), std::string::npos) << err;
  const Model fm = robots::loadUrdfFile(p.string()).model;  // Fulcrum loads it
  EXPECT_EQ(fm.inertia[fm.bodyIndex("l3")].m, 0.0);
  std::filesystem::remove(p);
}

TEST(OracleMujocoAdapter, ToyFreeJointMapsToFulcrumBase) {
  const ToyFile toy;
  const std::string path = toy.str();
  std::string err;
  auto mj = MujocoModel::loadUrdf(path, true, &err);
  ASSERT_TRUE(mj) << err;
  mj->neutralize();
  Model fm = robots::loadUrdfFile(path, robots::UrdfOptions{true}).model;
  ASSERT_EQ(mj->m->nv, fm.nv);
  ASSERT_EQ(mj->m->nq, fm.nq);
  EXPECT_EQ(mj->m->jnt_type[0], mjJNT_FREE);
  const StateMap map(fm, *mj);
  // T is orthogonal and maps [w_B, v_B] to [R v_B, w_B].
  std::mt19937_64 rng(7);
  const VecX q = randomConfiguration(fm, rng);
  const MatX T = map.T(q);
  EXPECT_LE((T.transpose() * T - MatX::Identity(fm.nv, fm.nv)).cwiseAbs().maxCoeff(), 1e-15);
  VecX v = VecX::Zero(fm.nv);
  v.segment<3>(3) = Vec3(1.0, 2.0, 3.0);  // v_B only
  map.setState(q, v, mj->d);
  mj_forward(mj->m, mj->d);
  const Mat3 R = Quat(q[3], q[4], q[5], q[6]).toRotationMatrix();
  const Vec3 vw = R * Vec3(1.0, 2.0, 3.0);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(mj->d->qvel[k], vw[k], 1e-14);
    EXPECT_EQ(mj->d->qvel[3 + k], 0.0);
    EXPECT_NEAR(mj->d->xpos[3 + k], q[k], 1e-15);  // body 1 = root link at the base position
  }
}

TEST(OracleMujoco, ToyRobotFixed) {
  std::string skip;
  const ToyFile toy;
  const Maxima m = compare(toy.str(), false, &skip);
  ASSERT_TRUE(skip.empty()) << skip;
  report("toy", false, m);
  expectWithinTolerance("toy fixed", m);
}

TEST(OracleMujoco, ToyRobotFloating) {
  std::string skip;
  const ToyFile toy;
  const Maxima m = compare(toy.str(), true, &skip);
  ASSERT_TRUE(skip.empty()) << skip;
  report("toy", true, m);
  expectWithinTolerance("toy floating", m);
}

// ---------------------------------------------------------------------------
// Shared robots.
class OracleMujocoShared : public ::testing::TestWithParam<std::string> {};

TEST_P(OracleMujocoShared, FixedBase) {
  std::string skip;
  const Maxima m = compare(GetParam(), false, &skip);
  if (!skip.empty()) GTEST_SKIP() << "MuJoCo cannot load " << GetParam() << ": " << skip;
  report(robotName(GetParam()), false, m);
  expectWithinTolerance(GetParam() + " fixed", m);
}

TEST_P(OracleMujocoShared, FloatingBase) {
  std::string skip;
  const Maxima m = compare(GetParam(), true, &skip);
  if (!skip.empty()) GTEST_SKIP() << "MuJoCo cannot load " << GetParam() << ": " << skip;
  report(robotName(GetParam()), true, m);
  expectWithinTolerance(GetParam() + " floating", m);
}

INSTANTIATE_TEST_SUITE_P(Robots, OracleMujocoShared, ::testing::ValuesIn(sharedUrdfs()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = robotName(info.param);
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(OracleMujocoShared);

}  // namespace
}  // namespace fulcrum::test
