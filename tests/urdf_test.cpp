// URDF loading: every shared robot, and the quirks real files have.
#include <fstream>
#include <map>

#include "test_util.h"

namespace fulcrum::test {
namespace {

struct Expected {
  int movable;
  int links;
  double mass;
  int mimic;
};

// Facts from ../shared/robots/README.md.
const std::map<std::string, Expected>& expectedFacts() {
  static const std::map<std::string, Expected> facts = {
      {"nao", {42, 79, 5.305, 17}},    {"atlas", {30, 70, 175.1, 0}}, {"h1", {19, 25, 59.34, 0}},
      {"g1", {29, 39, 33.34, 0}},      {"icub", {32, 213, 33.06, 0}}, {"double_pendulum", {2, 3, 0.701, 0}},
      {"panda", {9, 13, 17.45, 1}},    {"solo12", {12, 17, 2.5, 0}},
  };
  return facts;
}

TEST(Urdf, EverySharedRobotLoads) {
  FULCRUM_SKIP_WITHOUT_SHARED();
  int checked = 0;
  for (const std::string& path : sharedUrdfs()) {
    const std::string folder = std::filesystem::path(path).parent_path().filename().string();
    auto it = expectedFacts().find(folder);
    ASSERT_NE(it, expectedFacts().end()) << "no facts for " << folder;
    for (bool floating : {false, true}) {
      const robots::UrdfResult r = robots::loadUrdfFile(path, {floating});
      const Model& m = r.model;
      EXPECT_EQ(m.njoints, it->second.movable) << path;
      EXPECT_EQ(static_cast<int>(m.frames.size()), it->second.links) << path;
      // README masses are rounded to 4 significant digits.
      EXPECT_NEAR(m.totalMass(), it->second.mass, 0.006 * it->second.mass) << path;
      EXPECT_EQ(static_cast<int>(r.warnings.size()), it->second.mimic) << path;
      EXPECT_EQ(m.nv, m.njoints + (floating ? 6 : 0)) << path;
      EXPECT_EQ(m.nq, m.njoints + (floating ? 7 : 0)) << path;
      for (int i = 0; i < m.nb; ++i) EXPECT_LT(m.parent[i], i) << path;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 8);
}

const char* kQuirks = R"(<?xml version="1.0"?>
<robot name="quirks">
  <gazebo reference="base"><material>Gazebo/Grey</material></gazebo>
  <mujoco><compiler discardvisual="true"/></mujoco>
  <link name="base">
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="2.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="arm">
    <inertial><origin xyz="0.1 0 0" rpy="0.3 0.2 0.1"/><mass value="1.0"/>
      <inertia ixx="0.001" ixy="0.0001" ixz="0" iyy="0.004" iyz="0" izz="0.004"/></inertial>
  </link>
  <link name="sensor_mount"/>
  <link name="shoulder"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1.000001"/>
    <limit lower="-1.5" upper="1.5" effort="12" velocity="3"/>
    <dynamics damping="0.05" friction="0.0"/>
  </joint>
  <joint name="mount" type="fixed">
    <parent link="arm"/><child link="sensor_mount"/>
    <origin xyz="0.2 0 0" rpy="0 0 1.5707963267948966"/>
    <axis xyz="0 0 0"/>
  </joint>
  <joint name="shoulder_dummy" type="fixed">
    <parent link="base"/><child link="shoulder"/>
  </joint>
  <transmission name="t1"><type>transmission_interface/SimpleTransmission</type></transmission>
</robot>)";

TEST(Urdf, QuirksAreHandled) {
  const robots::UrdfResult r = robots::loadUrdfString(kQuirks, "quirks.urdf");
  const Model& m = r.model;
  EXPECT_TRUE(r.warnings.empty());
  ASSERT_EQ(m.njoints, 1);
  EXPECT_EQ(m.joint_names[0], "shoulder");   // joint and link names are separate namespaces
  EXPECT_GE(m.frameIndex("shoulder"), 0);
  EXPECT_NEAR(m.axis[0].norm(), 1.0, 1e-15);  // slightly non-unit axis normalised
  EXPECT_DOUBLE_EQ(m.limits[0].lower, -1.5);
  EXPECT_DOUBLE_EQ(m.limits[0].effort, 12.0);
  EXPECT_DOUBLE_EQ(m.limits[0].velocity, 3.0);
  EXPECT_DOUBLE_EQ(m.damping[0], 0.05);
  EXPECT_DOUBLE_EQ(m.totalMass(), 3.0);
  EXPECT_EQ(m.frames.size(), 4u);
  // The world-welded base is counted in the CoM.
  Data d(m);
  VecX q(1);
  q << 0.0;
  centerOfMass(m, d, q);
  EXPECT_NEAR(d.com.z(), (2.0 * 0.05 + 1.0 * 0.2) / 3.0, 1e-15);
  EXPECT_NEAR(d.com.x(), 0.1 / 3.0, 1e-15);
  // The merged fixed child is a frame at arm * (0.2, 0, 0) rotated 90 deg about z.
  q << 0.4;
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  const int f = m.frameIndex("sensor_mount");
  const Mat3 Rz = Eigen::AngleAxisd(0.4, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_LE((d.oMf[f].p - (Vec3(0, 0, 0.2) + Rz * Vec3(0.2, 0, 0))).norm(), 1e-15);
  EXPECT_LE((d.oMf[f].R - Rz * Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix()).norm(), 1e-15);
  // Rotated inertial frame: the body inertia is R I R^T about the offset CoM.
  Mat3 I;
  I << 0.001, 0.0001, 0, 0.0001, 0.004, 0, 0, 0, 0.004;
  const Mat3 R = (Eigen::AngleAxisd(0.1, Vec3::UnitZ()) * Eigen::AngleAxisd(0.2, Vec3::UnitY()) *
                  Eigen::AngleAxisd(0.3, Vec3::UnitX())).toRotationMatrix();
  EXPECT_LE((m.inertia[0].Ic - R * I * R.transpose()).norm(), 1e-15);
  EXPECT_LE((m.inertia[0].c - Vec3(0.1, 0, 0)).norm(), 1e-15);
}

TEST(Urdf, MimicJointsLoadIndependentlyWithAWarning) {
  const std::string xml = R"(<robot name="mimic">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="a"><inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="b"><inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="ja" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
  <joint name="jb" type="revolute"><parent link="base"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="ja" multiplier="2" offset="0"/></joint>
</robot>)";
  const robots::UrdfResult r = robots::loadUrdfString(xml, "mimic.urdf");
  EXPECT_EQ(r.model.njoints, 2);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("joint 'jb' mimics 'ja'"), std::string::npos);
  EXPECT_EQ(r.model.joint_types[r.model.jointIndex("ja")], JointType::Continuous);
  EXPECT_TRUE(std::isinf(r.model.limits[r.model.jointIndex("ja")].lower));
}

TEST(Urdf, MasslessMovingLeafLoadsWithAWarning) {
  // The mass matrix is singular: the loader says so (and strict_inertia makes it
  // an error); ABA names the joint (tests/urdf_policy_test.cpp).
  const std::string xml = R"(<robot name="ghost">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="ghost"/>
  <joint name="idle" type="revolute"><parent link="base"/><child link="ghost"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";
  const robots::UrdfResult r = robots::loadUrdfString(xml, "ghost.urdf");
  EXPECT_EQ(r.model.njoints, 1);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0].rfind("ghost.urdf: joint 'idle' moves a subtree (from link 'ghost')", 0), 0u) << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("singular"), std::string::npos) << r.warnings[0];
  robots::UrdfOptions strict;
  strict.strict_inertia = true;
  try {
    robots::loadUrdfString(xml, "ghost.urdf", strict);
    FAIL() << "expected a ModelError";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()), r.warnings[0]);
  }
}

// The visuals fulcrum view draws (robots::loadUrdfVisuals): each geometry kind,
// origins, inline and named materials, and each link's inertial.
TEST(Urdf, VisualsAreRead) {
  const std::string xml = R"(<robot name="v">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <link name="base">
    <inertial><origin xyz="0 0 0.1"/><mass value="2"/><inertia ixx="0.1" iyy="0.2" izz="0.3" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.5" rpy="0 0 1.5707963267948966"/><geometry><box size="0.1 0.2 0.3"/></geometry><material name="red"/></visual>
    <visual><geometry><cylinder radius="0.05" length="0.4"/></geometry><material name="m"><color rgba="0 0.5 1 0.5"/></material></visual>
  </link>
  <link name="tip">
    <visual><geometry><sphere radius="0.02"/></geometry></visual>
    <visual><geometry><mesh filename="package://p/m.stl" scale="2 2 2"/></geometry></visual>
  </link>
  <joint name="j" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";
  const std::vector<robots::LinkVisuals> v = robots::loadUrdfVisuals(xml, "v.urdf");
  ASSERT_EQ(v.size(), 2u);
  ASSERT_EQ(v[0].link, "base");
  ASSERT_EQ(v[0].shapes.size(), 2u);
  EXPECT_EQ(v[0].mass, 2.0);
  EXPECT_EQ(v[0].inertial_frame.p, Vec3(0, 0, 0.1));
  EXPECT_EQ(v[0].inertia(2, 2), 0.3);
  const robots::VisualShape& box = v[0].shapes[0];
  EXPECT_EQ(box.kind, robots::VisualShape::Kind::Box);
  EXPECT_EQ(box.size, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(box.origin.p, Vec3(0, 0, 0.5));
  EXPECT_NEAR((box.origin.R * Vec3::UnitX() - Vec3::UnitY()).norm(), 0.0, 1e-12);
  EXPECT_TRUE(box.has_color);
  EXPECT_EQ(box.rgba[0], 1.0);
  EXPECT_EQ(box.rgba[1], 0.0);
  const robots::VisualShape& cyl = v[0].shapes[1];
  EXPECT_EQ(cyl.kind, robots::VisualShape::Kind::Cylinder);
  EXPECT_EQ(cyl.size, Vec3(0.05, 0.4, 0.0));
  EXPECT_TRUE(cyl.has_color);
  EXPECT_EQ(cyl.rgba[3], 0.5);
  ASSERT_EQ(v[1].link, "tip");
  EXPECT_EQ(v[1].mass, 0.0);
  ASSERT_EQ(v[1].shapes.size(), 2u);
  EXPECT_EQ(v[1].shapes[0].kind, robots::VisualShape::Kind::Sphere);
  EXPECT_EQ(v[1].shapes[0].size.x(), 0.02);
  EXPECT_FALSE(v[1].shapes[0].has_color);
  EXPECT_EQ(v[1].shapes[1].kind, robots::VisualShape::Kind::Mesh);
  EXPECT_EQ(v[1].shapes[1].mesh_filename, "package://p/m.stl");
  EXPECT_EQ(v[1].shapes[1].mesh_scale, Vec3(2, 2, 2));
  EXPECT_THROW(robots::loadUrdfVisuals("<robot name='x'><link name='a'/><joint name='j' type='fixed'><parent link='a'/><child link='b'/></joint></robot>", "bad.urdf"), ModelError);
}

}  // namespace
}  // namespace fulcrum::test
