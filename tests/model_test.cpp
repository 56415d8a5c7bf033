// ModelBuilder: ordering, welding, indices and validation messages.
#include <type_traits>
#include <utility>

#include "test_util.h"

namespace fulcrum::test {
namespace {

Inertia box(double m, double a, double b, double c, const Vec3& com = Vec3::Zero()) {
  return Inertia(m, com, Vec3(m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12).asDiagonal());
}

ModelBuilder::JointSpec rev(const std::string& name, const Vec3& axis, const Vec3& offset = Vec3::Zero()) {
  ModelBuilder::JointSpec j;
  j.name = name;
  j.axis = axis;
  j.placement = Transform(Mat3::Identity(), offset);
  return j;
}

TEST(Model, WeldsFixedJointsAndKeepsFrames) {
  ModelBuilder b("welded");
  b.addRoot("base", box(1.0, 0.2, 0.2, 0.2), true);
  b.addLink("base", rev("j1", Vec3::UnitZ(), Vec3(0, 0, 0.1)), "l1", box(0.5, 0.1, 0.1, 0.4, Vec3(0, 0, 0.2)));
  ModelBuilder::JointSpec fx;
  fx.name = "weld";
  fx.type = JointType::Fixed;
  fx.axis = Vec3::Zero();  // a zero axis on a fixed joint is harmless
  fx.placement = Transform(Eigen::AngleAxisd(0.3, Vec3::UnitX()).toRotationMatrix(), Vec3(0, 0, 0.4));
  b.addLink("l1", fx, "tip", box(0.2, 0.05, 0.05, 0.05));
  b.addFrame("tool", "tip", Transform(Mat3::Identity(), Vec3(0.01, 0, 0)));
  const Model m = b.build();
  EXPECT_EQ(m.nb, 2);
  EXPECT_EQ(m.nq, 8);
  EXPECT_EQ(m.nv, 7);
  EXPECT_EQ(m.njoints, 1);
  EXPECT_EQ(m.frames.size(), 4u);
  EXPECT_NEAR(m.totalMass(), 1.7, 1e-15);
  EXPECT_NEAR(m.inertia[1].m, 0.7, 1e-15);
  // Merged CoM: (0.5 * 0.2 + 0.2 * 0.4) / 0.7 along z.
  EXPECT_NEAR(m.inertia[1].c.z(), (0.5 * 0.2 + 0.2 * 0.4) / 0.7, 1e-15);
  const int tip = m.frameIndex("tip"), tool = m.frameIndex("tool");
  ASSERT_GE(tip, 0);
  ASSERT_GE(tool, 0);
  EXPECT_EQ(m.frames[tip].body, 1);
  EXPECT_EQ(m.frames[tool].kind, Frame::Kind::Extra);
  Data d(m);
  VecX q = m.neutral();
  q[7] = 0.5;
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  const Mat3 Rz = Eigen::AngleAxisd(0.5, Vec3::UnitZ()).toRotationMatrix();
  const Mat3 Rx = Eigen::AngleAxisd(0.3, Vec3::UnitX()).toRotationMatrix();
  EXPECT_LE((d.oMf[tip].p - Vec3(0, 0, 0.5)).norm(), 1e-15);
  EXPECT_LE((d.oMf[tip].R - Rz * Rx).norm(), 1e-15);
  EXPECT_LE((d.oMf[tool].p - (Vec3(0, 0, 0.5) + Rz * Rx * Vec3(0.01, 0, 0))).norm(), 1e-15);
}

TEST(Model, IndicesAndDofParents) {
  ModelBuilder b("tree");
  b.addRoot("base", box(1.0, 0.2, 0.2, 0.2), true);
  b.addLink("base", rev("a", Vec3::UnitX()), "la", box(1, .1, .1, .1));
  b.addLink("la", rev("b", Vec3::UnitY()), "lb", box(1, .1, .1, .1));
  b.addLink("base", rev("c", Vec3::UnitZ()), "lc", box(1, .1, .1, .1));
  const Model m = b.build();
  ASSERT_EQ(m.joint_names, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(m.jointV(0), 6);
  EXPECT_EQ(m.jointQ(2), 9);
  EXPECT_EQ(m.dof_parent, (std::vector<int>{-1, 0, 1, 2, 3, 4, 5, 6, 5}));
  EXPECT_EQ(m.subtree_end, (std::vector<int>{4, 3, 3, 4}));
  EXPECT_EQ(m.jointIndex("b"), 1);
  EXPECT_EQ(m.jointIndex("nope"), -1);
  EXPECT_THROW(m.jointIndexOrThrow("nope"), ModelError);
  try {
    m.jointIndexOrThrow("elbow_typo");
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("elbow_typo"), std::string::npos);
  }
}

TEST(Model, NormalisesAxes) {
  ModelBuilder b("axes");
  b.addRoot("base", Inertia::Zero(), false);
  b.addLink("base", rev("j", Vec3(0, 0, 1.0000001)), "l", box(1, .1, .1, .1, Vec3(0.1, 0, 0)));
  const Model m = b.build();
  EXPECT_NEAR(m.axis[0].norm(), 1.0, 1e-15);
}

std::string buildError(const std::function<void(ModelBuilder&)>& f, bool strict = false) {
  ModelBuilder b("bad");
  b.addRoot("base", Inertia::Zero(), false);
  InertiaPolicy p;
  p.strict_inertia = strict;
  b.setInertiaPolicy(p);
  try {
    f(b);
    b.build();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

// The warnings of a model that builds (one line each, joined by '\n').
std::string buildWarning(const std::function<void(ModelBuilder&)>& f) {
  ModelBuilder b("warn");
  b.addRoot("base", Inertia::Zero(), false);
  f(b);
  std::vector<std::string> w;
  b.build(&w);
  std::string all;
  for (const std::string& s : w) all += s + "\n";
  return all;
}

TEST(Model, ValidationMessagesNameTheCulprit) {
  const auto has = [](const std::string& msg, const std::string& part) {
    EXPECT_NE(msg.find(part), std::string::npos) << "message '" << msg << "' lacks '" << part << "'";
  };
  has(buildError([](ModelBuilder& b) { b.addLink("base", rev("j", Vec3::UnitZ()), "l", box(-1, 1, 1, 1)); }),
      "link 'l': negative mass");
  // A triangle violation is a warning (docs/conventions.md, "Inertia policy"),
  // an error under strict_inertia.
  has(buildWarning([](ModelBuilder& b) {
        b.addLink("base", rev("j", Vec3::UnitZ()), "l", Inertia(1, Vec3::Zero(), Vec3(1, 1, 3).asDiagonal()));
      }),
      "link 'l': principal moments of inertia (1, 1, 3) violate the triangle inequality (1 + 1 < 3)");
  has(buildError(
          [](ModelBuilder& b) {
            b.addLink("base", rev("j", Vec3::UnitZ()), "l", Inertia(1, Vec3::Zero(), Vec3(1, 1, 3).asDiagonal()));
          },
          true),
      "link 'l': principal moments of inertia (1, 1, 3) violate the triangle inequality (1 + 1 < 3)");
  has(buildError([](ModelBuilder& b) {
        b.addLink("base", rev("j", Vec3::UnitZ()), "l", Inertia(1, Vec3::Zero(), Vec3(1, -1, 1).asDiagonal()));
      }),
      "link 'l': inertia tensor is not positive semi-definite (smallest principal moment -1, below the tolerance");
  has(buildError([](ModelBuilder& b) { b.addLink("base", rev("jz", Vec3::Zero()), "l", box(1, 1, 1, 1)); }),
      "joint 'jz': zero-length axis");
  has(buildError([](ModelBuilder& b) {
        b.addLink("base", rev("j", Vec3::UnitZ()), "l", box(1, 1, 1, 1));
        b.addLink("base", rev("j", Vec3::UnitZ()), "l2", box(1, 1, 1, 1));
      }),
      "duplicate joint name 'j'");
  has(buildError([](ModelBuilder& b) {
        b.addLink("base", rev("j", Vec3::UnitZ()), "l", box(1, 1, 1, 1));
        b.addLink("base", rev("j2", Vec3::UnitZ()), "l", box(1, 1, 1, 1));
      }),
      "duplicate link name 'l'");
  has(buildError([](ModelBuilder& b) { b.addLink("nowhere", rev("j", Vec3::UnitZ()), "l", box(1, 1, 1, 1)); }),
      "unknown parent link 'nowhere'");
  // A joint moving only a massless, armature-free leaf makes M singular: a
  // warning (ABA names the joint at run time), an error under strict_inertia.
  const auto ghost = [](ModelBuilder& b) {
    b.addLink("base", rev("j1", Vec3::UnitZ()), "l1", box(1, 1, 1, 1));
    b.addLink("l1", rev("idle", Vec3::UnitX()), "ghost", Inertia::Zero());
  };
  has(buildWarning(ghost), "joint 'idle' moves a subtree (from link 'ghost')");
  has(buildError(ghost, true), "joint 'idle' moves a subtree (from link 'ghost')");
  // ... but armature makes it regular.
  EXPECT_EQ(buildError([](ModelBuilder& b) {
              auto j = rev("idle", Vec3::UnitX());
              j.armature = 0.01;
              b.addLink("base", j, "ghost", Inertia::Zero());
            }),
            "");
  // A point mass on the axis has no inertia about it either.
  has(buildWarning([](ModelBuilder& b) {
        b.addLink("base", rev("spin", Vec3::UnitZ()), "pt", Inertia(1.0, Vec3(0, 0, 0.3), Mat3::Zero()));
      }),
      "joint 'spin' moves a subtree");
  Inertia nan_mass = box(1, 1, 1, 1);
  nan_mass.m = std::numeric_limits<double>::quiet_NaN();
  has(buildError([&](ModelBuilder& b) { b.addLink("base", rev("j", Vec3::UnitZ()), "l", nan_mass); }),
      "mass is not finite");
  has(buildError([](ModelBuilder& b) {
        auto j = rev("j", Vec3::UnitZ());
        j.limits.lower = 1.0;
        j.limits.upper = -1.0;
        b.addLink("base", j, "l", box(1, 1, 1, 1));
      }),
      "lower limit");
  has(buildError([](ModelBuilder& b) {
        auto j = rev("j", Vec3::UnitZ());
        j.placement.p = Vec3(std::numeric_limits<double>::infinity(), 0, 0);
        b.addLink("base", j, "l", box(1, 1, 1, 1));
      }),
      "joint 'j': origin is not finite");
}

}  // namespace
}  // namespace fulcrum::test

namespace fulcrum::test {
namespace {

// A chain of three bodies on a floating base, axes along y, x and a general one.
Model chain(const Vec3& third_axis, const Inertia& second) {
  ModelBuilder b("chain");
  b.addRoot("base", box(2.0, 0.3, 0.2, 0.1), true);
  b.addLink("base", rev("a", Vec3::UnitY(), Vec3(0, 0.1, 0)), "la", box(1.0, 0.1, 0.1, 0.4, Vec3(0, 0, 0.2)));
  b.addLink("la", rev("b", Vec3::UnitX(), Vec3(0, 0, 0.4)), "lb", second);
  b.addLink("lb", rev("c", third_axis, Vec3(0, 0, 0.3)), "lc", box(0.3, 0.1, 0.1, 0.2, Vec3(0, 0, 0.1)));
  return b.build();
}

// Derived data cannot go stale: the arrays they depend on are read-only, and
// the setters recompute them, so rnea(aba(tau)) = tau after any change (an
// inertia written past its setter would leave the 6x6 cache behind).
static_assert(!std::is_assignable_v<decltype((std::declval<Model&>().inertia[0])), Inertia>);
static_assert(!std::is_assignable_v<decltype((std::declval<Model&>().axis[0])), Vec3>);
static_assert(!std::is_assignable_v<decltype((std::declval<Model&>().Xtree[0])), Transform>);
static_assert(!std::is_assignable_v<decltype((std::declval<Model&>().parent[0])), int>);

TEST(Model, SettersKeepDerivedDataConsistent) {
  const Inertia heavy = box(5.0, 0.2, 0.1, 0.3, Vec3(0.02, 0, 0.1));
  const Vec3 tilted = Vec3(0.3, -0.4, 0.866).normalized();
  Model m = chain(Vec3::UnitZ(), box(0.5, 0.1, 0.1, 0.3, Vec3(0, 0, 0.15)));
  m.setBodyInertia(2, heavy);
  m.setJointAxis(3, tilted);
  // The same numbers straight from the builder: every derived array and every
  // algorithm agrees bit for bit.
  const Model ref = chain(tilted, heavy);
  EXPECT_EQ(m.totalMass(), ref.totalMass());
  EXPECT_EQ(m.totalMass(), 2.0 + 1.0 + 5.0 + 0.3);
  for (int b = 0; b < m.nb; ++b) {
    EXPECT_EQ(m.subtree_mass[b], ref.subtree_mass[b]) << b;
    EXPECT_EQ(m.inertia_matrix[b], ref.inertia_matrix[b]) << b;
    EXPECT_EQ(m.axis_index[b], ref.axis_index[b]) << b;
    EXPECT_EQ(m.axis_sign[b], ref.axis_sign[b]) << b;
  }
  EXPECT_EQ(m.axis_index[3], -1);  // general axis now
  EXPECT_EQ(m.subtree_mass[1], 1.0 + 5.0 + 0.3);
  Data d(m), dr(ref);
  VecX q = m.neutral();
  q.segment<3>(0) << 0.1, 0.2, 0.3;
  q.tail(3) << 0.4, -0.7, 1.1;
  VecX v(m.nv), tau(m.nv);
  for (int i = 0; i < m.nv; ++i) {
    v[i] = 0.1 * (i + 1) - 0.4;
    tau[i] = i < 6 ? 0.0 : 0.5 * (i - 5);
  }
  const VecX qdd = aba(m, d, q, v, tau);
  EXPECT_EQ(qdd, aba(ref, dr, q, v, tau));
  const VecX back = rnea(m, d, q, v, qdd);
  EXPECT_LE((back - tau).cwiseAbs().maxCoeff(), 1e-12) << back.transpose();
  m.setJointPlacement(2, Transform(Eigen::AngleAxisd(0.2, Vec3::UnitZ()).toRotationMatrix(), Vec3(0, 0, 0.4)));
  EXPECT_FALSE(m.xtree_rot_identity[2]);
  const VecX qdd2 = aba(m, d, q, v, tau);
  EXPECT_LE((rnea(m, d, q, v, qdd2) - tau).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Model, SettersRefuseBadInputNamingTheBody) {
  Model m = chain(Vec3::UnitZ(), box(0.5, 0.1, 0.1, 0.3));
  const Model before = m;
  auto expectError = [&](auto&& f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no error for " << needle;
    } catch (const ModelError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError([&] { m.setBodyInertia(2, Inertia(-1.0, Vec3::Zero(), Mat3::Identity())); }, "'lb'");
  expectError([&] { m.setBodyInertia(9, box(1, 1, 1, 1)); }, "body 9 is not in [0, 4)");
  expectError([&] { m.setJointAxis(3, Vec3::Zero()); }, "joint axis of body 'lc': zero-length axis");
  expectError([&] { m.setJointAxis(0, Vec3::UnitX()); }, "free-flyer has no axis");
  expectError([&] { m.setJointAxis(1, Vec3(NAN, 0, 1)); }, "not finite");
  expectError([&] { m.setJointPlacement(2, Transform(2.0 * Mat3::Identity(), Vec3::Zero())); }, "not a rotation");
  // Nothing changed.
  EXPECT_EQ(m.totalMass(), before.totalMass());
  for (int b = 0; b < m.nb; ++b) EXPECT_EQ(m.inertia_matrix[b], before.inertia_matrix[b]);
}

}  // namespace
}  // namespace fulcrum::test
