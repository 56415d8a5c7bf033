// The inertia policy (docs/conventions.md, "Inertia policy"): repairable
// defects load with a warning, strict_inertia makes them errors, balance_inertia
// repairs triangle violations as MuJoCo's balanceinertia does, and joints that
// move no inertia load with a warning (or are welded / given armature on
// request) and make the dynamics fail with the joint's name, never a NaN.
// Fixtures: tests/data/urdf_policy/.
#include <fstream>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "fulcrum/sim/world.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

std::string policyFile(const std::string& f) { return testData("urdf_policy/" + f); }

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string num(double x) { return formatNumber(x); }

robots::UrdfResult load(const std::string& f, robots::UrdfOptions o = {}) {
  return robots::loadUrdfFile(policyFile(f), o);
}

std::string loadError(const std::string& f, robots::UrdfOptions o = {}) {
  try {
    load(f, o);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

robots::UrdfOptions strict() {
  robots::UrdfOptions o;
  o.strict_inertia = true;
  return o;
}
robots::UrdfOptions balanced() {
  robots::UrdfOptions o;
  o.balance_inertia = true;
  return o;
}

// Principal moments of the inertia of the link `link` (its body's inertia when
// nothing else is welded to it).
Vec3 moments(const Mat3& I) {
  Eigen::SelfAdjointEigenSolver<Mat3> es(I, Eigen::EigenvaluesOnly);
  return es.eigenvalues();
}

VecX randomState(int n, unsigned seed, double scale) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  VecX x(n);
  for (int i = 0; i < n; ++i) x[i] = u(rng);
  return x;
}

// --------------------------------------------------------------------------
// Negative principal moments

TEST(InertiaPolicy, TinyNegativeMomentLoadsAsZeroWithAWarning) {
  const std::string path = policyFile("tiny_negative_moment.urdf");
  const robots::UrdfResult r = load("tiny_negative_moment.urdf");
  const double tol = InertiaPolicy::kNegativeMomentTolerance * 0.1;  // base: 0.1 kg m^2
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0], path + ": link 'sensor': principal moment of inertia " + num(-5e-8) +
                               " is negative (principal moments (" + num(-5e-8) + ", " + num(0.001) + ", " + num(0.001) +
                               ")), within the tolerance -" + num(tol) +
                               " = -1e-06 x the largest principal moment in the model " + num(0.1) + ": treated as 0");
  // The moment is 0 in the model; the others are untouched.
  const Model& m = r.model;
  ASSERT_EQ(m.nb, 1);
  EXPECT_EQ(m.inertia[0].Ic(0, 0), 0.0);
  EXPECT_EQ(m.inertia[0].Ic(1, 1), 0.001);
  EXPECT_EQ(m.inertia[0].Ic(2, 2), 0.001);
  // strict: the same text, as an error.
  EXPECT_EQ(loadError("tiny_negative_moment.urdf", strict()), r.warnings[0]);
}

TEST(InertiaPolicy, RoundingSizeNegativeMomentWithOffDiagonalTermsIsTreatedAsZero) {
  // A 1e-6 kg antenna whose tensor was scaled down from a bigger part without
  // its off-diagonal terms: smallest principal moment about -3.6e-8, against a
  // largest of about 8.7e-8 on the link itself (-40 %), but negligible next to
  // the base's 0.5: the tolerance is relative to the model's largest moment.
  Mat3 I;
  I << 2.5e-8, 6e-8, 1e-8, 6e-8, 3e-8, 1e-8, 1e-8, 1e-8, 4e-8;
  const Vec3 e = moments(I);
  ASSERT_LT(e[0], -3e-8);
  ModelBuilder b("antenna");
  b.addRoot("base", Inertia(30, Vec3::Zero(), Vec3(0.4, 0.45, 0.5).asDiagonal()), true);
  ModelBuilder::JointSpec fx;
  fx.name = "antenna_joint";
  fx.type = JointType::Fixed;
  fx.placement = Transform(Mat3::Identity(), Vec3(-0.2, 0.1, 0.2));
  b.addLink("base", fx, "antenna", Inertia(1e-6, Vec3::Zero(), I));
  std::vector<std::string> w;
  const Model m = b.build(&w);
  ASSERT_GE(w.size(), 1u);
  EXPECT_NE(w[0].find("link 'antenna': principal moment of inertia " + num(e[0]) + " is negative"), std::string::npos)
      << w[0];
  EXPECT_NE(w[0].find("tolerance -" + num(1e-6 * 0.5)), std::string::npos) << w[0];
  // The repaired tensor is positive semi-definite; its other moments are kept.
  const Inertia fixed = ModelBuilder::checkInertia(Inertia(1e-6, Vec3::Zero(), I), "link 'antenna'", InertiaPolicy{},
                                                   nullptr, 0.5);
  const Vec3 ef = moments(fixed.Ic);
  EXPECT_GE(ef[0], -1e-22);
  EXPECT_LE(std::abs(ef[0]), 1e-22);
  EXPECT_NEAR(ef[1], e[1], 1e-22);
  EXPECT_NEAR(ef[2], e[2], 1e-22);
  EXPECT_NEAR(m.totalMass(), 30.000001, 1e-12);
  // Alone (its own largest moment as the scale), the same tensor is refused.
  EXPECT_THROW(ModelBuilder::validateInertia(Inertia(1e-6, Vec3::Zero(), I), "link 'antenna'"), ModelError);
}

TEST(InertiaPolicy, ClearlyNegativeMomentIsAnError) {
  const std::string path = policyFile("negative_moment.urdf");
  for (const bool floating : {false, true}) {
    robots::UrdfOptions o;
    o.floating = floating;
    o.balance_inertia = true;  // no option repairs it
    const std::string w = loadError("negative_moment.urdf", o);
    EXPECT_EQ(w, path + ": link 'upper_arm': inertia tensor is not positive semi-definite (smallest principal moment " +
                     num(-0.021) + ", below the tolerance -" + num(1e-6 * 0.1) +
                     " = -1e-06 x the largest principal moment in the model " + num(0.1) + ")");
  }
}

// --------------------------------------------------------------------------
// Triangle inequality

TEST(InertiaPolicy, PointLikeDummyRootLoadsWithATriangleWarning) {
  const std::string path = policyFile("dummy_root.urdf");
  for (const bool floating : {false, true}) {
    robots::UrdfOptions o;
    o.floating = floating;
    const robots::UrdfResult r = load("dummy_root.urdf", o);
    // -1e-22 next to 3e-6 is round-off: no negative-moment warning, only the triangle.
    ASSERT_EQ(r.warnings.size(), 1u) << r.warnings[0];
    EXPECT_EQ(r.warnings[0], path + ": link 'base': principal moments of inertia (" + num(-1e-22) + ", " + num(2e-22) +
                                 ", " + num(3e-6) + ") violate the triangle inequality (" + num(-1e-22) + " + " +
                                 num(2e-22) + " < " + num(3e-6) + ")");
    EXPECT_EQ(r.model.njoints, 1);
    EXPECT_NEAR(r.model.totalMass(), 11.001, 1e-12);
    // The dynamics are finite.
    Data d(r.model);
    const VecX qdd = aba(r.model, d, r.model.neutral(), VecX::Zero(r.model.nv), VecX::Zero(r.model.nv));
    EXPECT_TRUE(qdd.allFinite());
    EXPECT_EQ(loadError("dummy_root.urdf", [&] { auto s = strict(); s.floating = floating; return s; }()), r.warnings[0]);
  }
  // Balanced: the three moments become their mean.
  const robots::UrdfResult b = load("dummy_root.urdf", balanced());
  ASSERT_EQ(b.warnings.size(), 1u);
  const double mean = (-1e-22 + 2e-22 + 3e-6) / 3.0;
  EXPECT_NE(b.warnings[0].find(": balanced to their mean " + num(mean) + " (balance_inertia)"), std::string::npos)
      << b.warnings[0];
  // Fixed base: the root's inertia is in world_inertia (with the trunk's).
  const Inertia trunk(10, Vec3(0, 0, 0.02), Vec3(0.1, 0.2, 0.25).asDiagonal());
  const Inertia root(0.001, Vec3::Zero(), mean * Mat3::Identity());
  EXPECT_LE((b.model.worldInertia().Ic - (root + trunk).Ic).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(InertiaPolicy, SmallTriangleViolationLoadsWithAWarning) {
  const std::string path = policyFile("triangle_small.urdf");
  const std::string text = path + ": link 'finger': principal moments of inertia (" + num(0.01) + ", " + num(0.02) +
                           ", " + num(0.03075) + ") violate the triangle inequality (" + num(0.01) + " + " +
                           num(0.02) + " < " + num(0.03075) + ")";
  const robots::UrdfResult r = load("triangle_small.urdf");
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0], text);
  // Kept as written.
  EXPECT_EQ(r.model.inertia[0].Ic, Mat3(Vec3(0.01, 0.02, 0.03075).asDiagonal()));
  EXPECT_EQ(loadError("triangle_small.urdf", strict()), text);
  // Balanced: (0.01 + 0.02 + 0.03075) / 3 = 0.02025 on all three axes.
  const robots::UrdfResult b = load("triangle_small.urdf", balanced());
  const double mean = (0.01 + 0.02 + 0.03075) / 3.0;
  EXPECT_NEAR(mean, 0.02025, 1e-17);
  ASSERT_EQ(b.warnings.size(), 1u);
  EXPECT_EQ(b.warnings[0], text + ": balanced to their mean " + num(mean) + " (balance_inertia)");
  EXPECT_EQ(b.model.inertia[0].Ic, Mat3(mean * Mat3::Identity()));
  EXPECT_EQ(b.model.inertia[0].m, 0.2);
  EXPECT_EQ(b.model.inertia[0].c, Vec3(0.03, 0, 0));
  // strict + balance: the requested repair is made and reported, not refused.
  robots::UrdfOptions sb = balanced();
  sb.strict_inertia = true;
  EXPECT_EQ(load("triangle_small.urdf", sb).warnings, b.warnings);
}

TEST(InertiaPolicy, GrossTriangleViolationLoadsWithAWarning) {
  const std::string path = policyFile("triangle_gross.urdf");
  const std::string text = path + ": link 'sensor_mount': principal moments of inertia (" + num(0.001) + ", " +
                           num(0.001) + ", " + num(0.01) + ") violate the triangle inequality (" + num(0.001) + " + " +
                           num(0.001) + " < " + num(0.01) + ")";
  const robots::UrdfResult r = load("triangle_gross.urdf");
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0], text);
  EXPECT_EQ(loadError("triangle_gross.urdf", strict()), text);
  const robots::UrdfResult b = load("triangle_gross.urdf", balanced());
  ASSERT_EQ(b.warnings.size(), 1u);
  EXPECT_EQ(b.warnings[0], text + ": balanced to their mean " + num(0.012 / 3.0) + " (balance_inertia)");
  // The welded mount now weighs in with 0.004 on every axis: the body is the
  // arm plus a 0.05 kg part with inertia 0.004 * 1 at (0.2, 0, 0).
  const Inertia arm(1, Vec3(0.1, 0, 0), Vec3(0.002, 0.004, 0.004).asDiagonal());
  const Inertia mount(0.05, Vec3(0.2, 0, 0), (0.012 / 3.0) * Mat3::Identity());
  EXPECT_LE((b.model.inertia[0].Ic - (arm + mount).Ic).cwiseAbs().maxCoeff(), 1e-16);
  EXPECT_LE((r.model.inertia[0].Ic - (arm + Inertia(0.05, Vec3(0.2, 0, 0), Vec3(0.001, 0.001, 0.01).asDiagonal())).Ic)
                .cwiseAbs()
                .maxCoeff(),
            1e-16);
}

// --------------------------------------------------------------------------
// Errors that no option repairs

TEST(InertiaPolicy, NegativeAndNanMassAreErrors) {
  for (const robots::UrdfOptions& o : {robots::UrdfOptions{}, balanced(), strict()}) {
    EXPECT_EQ(loadError("negative_mass.urdf", o), policyFile("negative_mass.urdf") + ": link 'forearm': negative mass -0.5");
    const std::string nan = loadError("nan_mass.urdf", o);
    // urdfdom refuses the number itself; the message names the link and the value.
    EXPECT_EQ(nan.rfind(policyFile("nan_mass.urdf") + ": invalid URDF: ", 0), 0u) << nan;
    EXPECT_NE(nan.find("[forearm]"), std::string::npos) << nan;
    EXPECT_NE(nan.find("[nan]"), std::string::npos) << nan;
  }
  // Through the builder (a NaN that did not come from a file).
  ModelBuilder b("nan");
  b.addRoot("base", Inertia::Zero(), false);
  ModelBuilder::JointSpec j;
  j.name = "elbow";
  b.addLink("base", j, "forearm", Inertia(std::nan(""), Vec3::Zero(), Mat3::Identity()));
  try {
    b.build();
    ADD_FAILURE() << "built";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()), "link 'forearm': mass is not finite (nan)");
  }
  // Non-symmetric and absurd tensors stay errors, whatever the options.
  for (const bool balance : {false, true}) {
    InertiaPolicy p;
    p.balance_inertia = balance;
    Mat3 ns = Mat3::Identity();
    ns(0, 1) = 0.5;
    EXPECT_THROW(ModelBuilder::checkInertia(Inertia(1, Vec3::Zero(), ns), "x", p, nullptr), ModelError);
    EXPECT_THROW(ModelBuilder::checkInertia(Inertia(1, Vec3::Zero(), 1e10 * Mat3::Identity()), "x", p, nullptr),
                 ModelError);
  }
}

// --------------------------------------------------------------------------
// Joints that move no inertia

TEST(MasslessJoints, MasslessSubtreeLoadsWithAWarningAndAbaNamesTheJoint) {
  const std::string path = policyFile("massless_subtree.urdf");
  const std::string text = path +
                           ": joint 'gripper_joint' moves a subtree (from link 'gripper') with no mass or inertia about "
                           "its axis and no armature: the mass matrix is singular at every configuration (aba and "
                           "crba-based solves fail on it); weld the joint (weld_massless), give it armature "
                           "(massless_armature) or add mass";
  for (const bool floating : {false, true}) {
    robots::UrdfOptions o;
    o.floating = floating;
    const robots::UrdfResult r = load("massless_subtree.urdf", o);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_EQ(r.warnings[0], text);
    const Model& m = r.model;
    EXPECT_EQ(m.njoints, 3);
    Data d(m);
    for (unsigned seed : {1u, 2u, 3u}) {
      VecX q = randomState(m.nq, seed, 1.0);
      if (floating) q.segment<4>(3) = Vec4(1, 0, 0, 0);
      const VecX v = randomState(m.nv, seed + 10, 1.0), tau = randomState(m.nv, seed + 20, 1.0);
      try {
        aba(m, d, q, v, tau);
        ADD_FAILURE() << "aba returned";
      } catch (const ModelError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("aba: the articulated inertia of joint 'gripper_joint' is singular (D = 0", 0), 0u)
            << e.what();
      }
      // The CRBA-based solve refuses the zero pivot instead of dividing by it.
      crba(m, d, q);
      EXPECT_EQ(d.M(m.jointV(m.jointIndex("gripper_joint")), m.jointV(m.jointIndex("gripper_joint"))), 0.0);
      try {
        factorLTDL(m, d);
        ADD_FAILURE() << "factorLTDL returned";
      } catch (const ModelError& e) {
        EXPECT_EQ(std::string(e.what()), "LTDL: mass matrix is not positive definite at dof " +
                                             std::to_string(m.jointV(m.jointIndex("gripper_joint"))) +
                                             " (joint 'gripper_joint', pivot 0)");
      }
    }
    robots::UrdfOptions s = strict();
    s.floating = floating;
    EXPECT_EQ(loadError("massless_subtree.urdf", s), text);
  }
}

TEST(MasslessJoints, TheWorldReportsItAsADivergedStep) {
  const Model m = load("massless_subtree.urdf").model;
  sim::World w(m, std::make_shared<sim::StaticGround>(), {}, {}, sim::WorldConfig{});
  w.reset(VecX::Zero(m.nq), VecX::Zero(m.nv));
  EXPECT_EQ(w.step(), sim::StepStatus::Diverged);
  EXPECT_NE(w.lastError().find("simulation failed at step 1"), std::string::npos) << w.lastError();
  EXPECT_NE(w.lastError().find("joint 'gripper_joint' is singular"), std::string::npos) << w.lastError();
  EXPECT_EQ(w.state().step, 0);
  EXPECT_TRUE(w.state().q.allFinite());
}

TEST(MasslessJoints, WeldMasslessEqualsTheModelWithoutTheJoint) {
  const std::string path = policyFile("massless_subtree.urdf");
  robots::UrdfOptions o;
  o.weld_massless = true;
  const robots::UrdfResult r = load("massless_subtree.urdf", o);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0], path +
                               ": joint 'gripper_joint' moves a subtree (from link 'gripper') with no mass or inertia "
                               "about its axis and no armature: welded (weld_massless); its links stay frames");
  // The same file with the joint written as fixed.
  std::string xml = readText(path);
  const std::string from = R"(<joint name="gripper_joint" type="revolute">)";
  ASSERT_NE(xml.find(from), std::string::npos);
  xml.replace(xml.find(from), from.size(), R"(<joint name="gripper_joint" type="fixed">)");
  const robots::UrdfResult ref = robots::loadUrdfString(xml, "fixed.urdf");
  EXPECT_TRUE(ref.warnings.empty());
  const Model& m = r.model;
  ASSERT_EQ(m.njoints, 2);
  EXPECT_EQ(m.joint_names, ref.model.joint_names);
  EXPECT_EQ(m.frames.size(), ref.model.frames.size());
  EXPECT_GE(m.frameIndex("gripper_pad"), 0);
  Data d(m), dr(ref.model);
  for (unsigned seed : {4u, 5u}) {
    const VecX q = randomState(2, seed, 1.5), v = randomState(2, seed + 1, 1.0), tau = randomState(2, seed + 2, 2.0);
    const VecX qdd = aba(m, d, q, v, tau);
    ASSERT_TRUE(qdd.allFinite());
    EXPECT_EQ(qdd, aba(ref.model, dr, q, v, tau));
  }
}

TEST(MasslessJoints, MasslessArmatureMakesAbaAgreeWithTheCrbaSolve) {
  const std::string path = policyFile("massless_subtree.urdf");
  robots::UrdfOptions o;
  o.massless_armature = 0.01;
  const robots::UrdfResult r = load("massless_subtree.urdf", o);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0], path +
                               ": joint 'gripper_joint' moves a subtree (from link 'gripper') with no mass or inertia "
                               "about its axis and no armature: given armature 0.01 (massless_armature)");
  const Model& m = r.model;
  EXPECT_EQ(m.armature[m.jointV(m.jointIndex("gripper_joint"))], 0.01);
  EXPECT_EQ(m.armature[m.jointV(m.jointIndex("elbow"))], 0.0);
  Data d(m);
  for (unsigned seed : {6u, 7u, 8u}) {
    const VecX q = randomState(3, seed, 1.5), v = randomState(3, seed + 1, 1.0), tau = randomState(3, seed + 2, 2.0);
    const VecX qdd = aba(m, d, q, v, tau);
    ASSERT_TRUE(qdd.allFinite());
    VecX rhs = tau - nonLinearEffects(m, d, q, v);
    crba(m, d, q);
    factorLTDL(m, d);
    solveLTDL(m, d, rhs);
    EXPECT_LE((qdd - rhs).norm(), 1e-10 * rhs.norm()) << qdd.transpose() << " vs " << rhs.transpose();
    // The gripper joint spins a massless subtree: tau / armature.
    EXPECT_NEAR(qdd[2], tau[2] / 0.01, 1e-9 * std::abs(tau[2] / 0.01));
  }
  // Both options at once are refused.
  o.weld_massless = true;
  EXPECT_NE(loadError("massless_subtree.urdf", o).find("weld_massless and massless_armature exclude each other"),
            std::string::npos);
}

TEST(MasslessJoints, EveryKindIsFoundAndWeldingRemovesThemAll) {
  const robots::UrdfResult r = load("massless_fingers.urdf");
  std::vector<std::string> named;
  for (const std::string& w : r.warnings) {
    const size_t a = w.find("joint '");
    ASSERT_NE(a, std::string::npos) << w;
    named.push_back(w.substr(a + 7, w.find('\'', a + 7) - a - 7));
    EXPECT_NE(w.find("singular at every configuration"), std::string::npos) << w;
  }
  // Revolute with a massless non-coaxial joint below, that joint, prismatic,
  // and a point mass on the axis of a continuous joint. The wrist is fine.
  std::sort(named.begin(), named.end());
  EXPECT_EQ(named, (std::vector<std::string>{"finger_a_joint", "finger_a_tip_joint", "finger_b_joint", "spin"}));
  robots::UrdfOptions o;
  o.weld_massless = true;
  const robots::UrdfResult w = load("massless_fingers.urdf", o);
  EXPECT_EQ(w.warnings.size(), 4u);
  ASSERT_EQ(w.model.joint_names, (std::vector<std::string>{"wrist"}));
  EXPECT_EQ(w.model.frames.size(), 6u);  // every link stays a frame
  Data d(w.model);
  VecX q(1), v(1), tau(1);
  q << 0.3;
  v << -0.2;
  tau << 0.5;
  EXPECT_TRUE(aba(w.model, d, q, v, tau).allFinite());
  // strict: the first of them is an error.
  EXPECT_NE(loadError("massless_fingers.urdf", strict()).find("singular at every configuration"), std::string::npos);
}

TEST(MasslessJoints, SingularOnlyAtSomeConfigurationsIsLeftToAba) {
  // 'yaw' (z) carries, through a massless link and 'pitch' (x, at the same
  // origin), a point mass on the z axis at pitch = 0 only: M is singular at
  // pitch = 0 and regular elsewhere. The load-time check proves only what holds
  // at every configuration, so the model loads silently; ABA names the joint at
  // the singular configuration and is finite elsewhere.
  ModelBuilder b("sometimes");
  b.addRoot("base", Inertia(1, Vec3::Zero(), Mat3::Identity()), false);
  ModelBuilder::JointSpec yaw;
  yaw.name = "yaw";
  yaw.axis = Vec3::UnitZ();
  b.addLink("base", yaw, "gimbal", Inertia::Zero());
  ModelBuilder::JointSpec pitch;
  pitch.name = "pitch";
  pitch.axis = Vec3::UnitX();
  b.addLink("gimbal", pitch, "bob", Inertia(0.5, Vec3(0, 0, 0.3), Mat3::Zero()));
  std::vector<std::string> warnings;
  const Model m = b.build(&warnings);
  EXPECT_TRUE(warnings.empty()) << warnings[0];
  Data d(m);
  const VecX v = VecX::Zero(2), tau = VecX::Constant(2, 0.1);
  VecX q = VecX::Zero(2);
  try {
    aba(m, d, q, v, tau);
    ADD_FAILURE() << "aba returned at pitch = 0";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'yaw' is singular"), std::string::npos) << e.what();
  }
  q << 0.0, 0.4;
  EXPECT_TRUE(aba(m, d, q, v, tau).allFinite());
}

TEST(MasslessJoints, ABodyWithInertiaOffTheAxisIsNotFlagged) {
  // Coaxial joints with mass off the axis, a prismatic joint with mass, a
  // massless link carrying a massive one: all regular.
  ModelBuilder b("regular");
  b.addRoot("base", Inertia::Zero(), true);
  ModelBuilder::JointSpec j;
  j.name = "slide";
  j.type = JointType::Prismatic;
  j.axis = Vec3::UnitX();
  b.addLink("base", j, "carriage", Inertia::Zero());
  j.name = "turn";
  j.type = JointType::Revolute;
  j.axis = Vec3::UnitZ();
  b.addLink("carriage", j, "disc", Inertia(1, Vec3(0.1, 0, 0), Vec3(0.01, 0.01, 0.02).asDiagonal()));
  std::vector<std::string> warnings;
  const Model m = b.build(&warnings);
  EXPECT_TRUE(warnings.empty()) << warnings[0];
  EXPECT_EQ(m.njoints, 2);
}

// --------------------------------------------------------------------------
// The shared robots load exactly as before.

TEST(InertiaPolicy, SharedRobotsGetNoNewWarnings) {
  FULCRUM_SKIP_WITHOUT_SHARED();
  for (const std::string& path : sharedUrdfs()) {
    for (const bool floating : {false, true}) {
      robots::UrdfOptions o;
      o.floating = floating;
      const robots::UrdfResult r = robots::loadUrdfFile(path, o);
      for (const std::string& w : r.warnings) EXPECT_NE(w.find(" mimics '"), std::string::npos) << w;
      // strict changes nothing on them, and neither does balance.
      o.strict_inertia = true;
      const Model s = robots::loadUrdfFile(path, o).model;
      o.strict_inertia = false;
      o.balance_inertia = true;
      const Model bal = robots::loadUrdfFile(path, o).model;
      ASSERT_EQ(s.nb, r.model.nb);
      for (int i = 0; i < s.nb; ++i) {
        EXPECT_EQ(s.inertia[i].Ic, r.model.inertia[i].Ic) << path;
        EXPECT_EQ(bal.inertia[i].Ic, r.model.inertia[i].Ic) << path;
      }
    }
  }
}

}  // namespace
}  // namespace fulcrum::test
