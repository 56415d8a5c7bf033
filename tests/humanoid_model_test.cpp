// The project's 26-DOF humanoid (robots/models/humanoid26.urdf, docs/robots.md):
// structure, masses, standing geometry, symmetry, limits, and the scenario key
// poses (CoM over the support soles, nothing below the floor).
//
// Expected numbers come from the design in the URDF's header comment (link
// masses, joint offsets), written down here independently of the loader.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>
#include <urdf_parser/urdf_parser.h>

#include "cli_run.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

const std::string kHumanoid = std::string(FULCRUM_SOURCE_DIR) + "/robots/models/humanoid26.urdf";

constexpr double kBaseHeight = 0.32;  // pelvis origin above the floor when standing (docs/robots.md)
constexpr double kHipY = 0.045;       // hip and sole centre lateral offset
constexpr double kSoleHalfX = 0.05;   // sole rectangle 0.10 x 0.06 m
constexpr double kSoleHalfY = 0.03;

// Engine order: urdfdom's depth-first order with children by joint name
// (docs/robots.md, docs/conventions.md).
const std::vector<std::string>& jointNames() {
  static const std::vector<std::string> names = {
      "l_hip_yaw", "l_hip_roll", "l_hip_pitch", "l_knee_pitch", "l_ankle_pitch", "l_ankle_roll",
      "r_hip_yaw", "r_hip_roll", "r_hip_pitch", "r_knee_pitch", "r_ankle_pitch", "r_ankle_roll",
      "waist_yaw", "waist_pitch",
      "l_shoulder_pitch", "l_shoulder_roll", "l_upper_arm_yaw", "l_elbow_pitch", "l_wrist_yaw",
      "neck_yaw", "neck_pitch",
      "r_shoulder_pitch", "r_shoulder_roll", "r_upper_arm_yaw", "r_elbow_pitch", "r_wrist_yaw"};
  return names;
}

// Designed link masses (kg) and the height of each link's centre of mass above
// the floor when standing at q = 0 (m), from the joint offsets and shapes.
struct LinkDesign {
  double mass;
  double com_height;
};
const std::map<std::string, LinkDesign>& linkDesign() {
  static const std::map<std::string, LinkDesign> d = [] {
    std::map<std::string, LinkDesign> out = {
        {"pelvis", {1.10, 0.32}},  {"waist", {0.20, 0.36}}, {"torso", {1.90, 0.42}},
        {"neck", {0.08, 0.475}},   {"head", {0.56, 0.51}},
    };
    for (const char* s : {"l_", "r_"}) {
      const std::string p(s);
      out[p + "hip_yaw_link"] = {0.10, 0.29};
      out[p + "hip_roll_link"] = {0.15, 0.28};
      out[p + "thigh"] = {0.55, 0.22};
      out[p + "shank"] = {0.50, 0.10};
      out[p + "ankle_link"] = {0.15, 0.04};
      out[p + "foot"] = {0.25, 0.01};
      out[p + "shoulder"] = {0.05, 0.45};
      out[p + "upper_arm"] = {0.10, 0.425};
      out[p + "elbow"] = {0.08, 0.375};
      out[p + "forearm"] = {0.10, 0.31};
      out[p + "hand"] = {0.05, 0.245};
    }
    return out;
  }();
  return d;
}

Model load(bool floating) { return robots::loadUrdfFile(kHumanoid, {floating}).model; }

std::string mirrorName(const std::string& n) {
  if (n.rfind("l_", 0) == 0) return "r_" + n.substr(2);
  if (n.rfind("r_", 0) == 0) return "l_" + n.substr(2);
  return n;
}

// Reflection y -> -y maps a roll or yaw angle to its negative and keeps pitch.
bool flipsUnderMirror(const std::string& joint) {
  return joint.find("roll") != std::string::npos || joint.find("yaw") != std::string::npos;
}

Vec3 mirrored(const Vec3& x) { return Vec3(x.x(), -x.y(), x.z()); }

// ---------------------------------------------------------------------------
// Key poses (docs/robots.md, "Key poses"): joint name -> angle (rad); joints
// not named are zero.
using Pose = std::map<std::string, double>;

Pose both(const Pose& per_side) {
  Pose out;
  for (const auto& [k, v] : per_side) {
    out["l_" + k] = v;
    out["r_" + k] = v;
  }
  return out;
}
Pose merge(Pose a, const Pose& b) {
  for (const auto& [k, v] : b) a[k] = v;
  return a;
}

// (a) sit down and reach to the floor (paper Fig. 14): both feet flat.
Pose poseCrouch() {
  return merge(both({{"hip_pitch", -0.8}, {"knee_pitch", 1.4}, {"ankle_pitch", -0.6}, {"shoulder_pitch", -0.3}}),
               {{"waist_pitch", 0.3}});
}
Pose poseSitReach() {
  return merge(both({{"hip_pitch", -1.6}, {"knee_pitch", 2.3}, {"ankle_pitch", -0.6}, {"shoulder_pitch", -1.6}}),
               {{"waist_pitch", 1.3}});
}
// (b) weight on the right leg, left leg kick (paper Fig. 15).
Pose poseKickShift() {
  return merge(both({{"hip_roll", 0.25}, {"ankle_roll", -0.25}}), {{"r_shoulder_roll", -0.3}});
}
Pose poseKickLift() {
  return merge(poseKickShift(), {{"l_hip_pitch", -0.5}, {"l_knee_pitch", 1.0}, {"l_ankle_pitch", -0.5}});
}
Pose poseKickBack() {
  return merge(poseKickShift(), {{"l_hip_pitch", 0.5}, {"l_knee_pitch", 1.2}, {"waist_pitch", 0.2},
                                 {"l_shoulder_pitch", -0.6}, {"r_shoulder_pitch", 0.6},
                                 {"r_ankle_pitch", -0.06}, {"r_hip_pitch", 0.06}});
}
// The swing leg passes under the hip with the knee tucked, clear of the floor.
Pose poseKickPass() {
  return merge(poseKickShift(), {{"l_hip_pitch", -0.3}, {"l_knee_pitch", 1.3}, {"l_ankle_pitch", -0.4}});
}
Pose poseKickFront() {
  return merge(poseKickShift(), {{"l_hip_pitch", -1.2}, {"l_knee_pitch", 0.1}, {"l_ankle_pitch", 0.3},
                                 {"waist_pitch", -0.3}, {"l_shoulder_pitch", 0.6}, {"r_shoulder_pitch", -0.6},
                                 {"r_ankle_pitch", 0.08}, {"r_hip_pitch", -0.08}});
}

// Floating-base configuration with the pelvis placed so that `sole` lies flat
// on the floor at the world origin.
VecX standOn(const Model& m, const Pose& pose, const std::string& sole) {
  VecX q = m.neutral();
  for (const auto& [name, angle] : pose) q[m.jointQ(m.jointIndexOrThrow(name))] = angle;
  Data d(m);
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  const Transform base = d.oMf[m.frameIndexOrThrow(sole)].inverse();  // pelvis in the sole frame
  const Quat Q(base.R);
  q.segment<3>(0) = base.p;
  q[3] = Q.w();
  q[4] = Q.x();
  q[5] = Q.y();
  q[6] = Q.z();
  return q;
}

// Visual shapes read with urdfdom (independent of Fulcrum's loader): for each
// link, the 8 corners of its box (cylinders: their bounding box) in the link frame.
std::map<std::string, std::vector<Vec3>> linkCorners() {
  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(readWhole(kHumanoid));
  std::map<std::string, std::vector<Vec3>> out;
  if (!u) return out;
  for (const auto& [name, link] : u->links_) {
    if (!link->visual || !link->visual->geometry) continue;
    const urdf::Pose& o = link->visual->origin;
    const Vec3 c(o.position.x, o.position.y, o.position.z);
    Vec3 half;
    if (auto b = std::dynamic_pointer_cast<urdf::Box>(link->visual->geometry)) {
      half = 0.5 * Vec3(b->dim.x, b->dim.y, b->dim.z);
    } else if (auto cy = std::dynamic_pointer_cast<urdf::Cylinder>(link->visual->geometry)) {
      half = Vec3(cy->radius, cy->radius, 0.5 * cy->length);
    } else {
      continue;
    }
    for (int k = 0; k < 8; ++k)
      out[name].push_back(c + Vec3((k & 1 ? 1 : -1) * half.x(), (k & 2 ? 1 : -1) * half.y(),
                                   (k & 4 ? 1 : -1) * half.z()));
  }
  return out;
}

// Lowest point of the named links' shapes (all links when prefix is empty).
double lowestPoint(const Model& m, const Data& d, const std::string& prefix = "") {
  static const std::map<std::string, std::vector<Vec3>> corners = linkCorners();
  double z = 1e9;
  for (const auto& [name, pts] : corners) {
    if (name.rfind(prefix, 0) != 0) continue;
    const Transform& X = d.oMf[m.frameIndexOrThrow(name)];
    for (const Vec3& p : pts) z = std::min(z, X.actPoint(p).z());
  }
  return z;
}

struct PoseResult {
  Vec3 com;
  Vec3 l_sole, r_sole;
  Mat3 l_sole_R, r_sole_R;
  double lowest;         // whole robot
  double lowest_l_foot;  // left foot
  Vec3 l_hand, r_hand;
};

PoseResult evaluate(const Model& m, const Pose& pose, const std::string& support) {
  const VecX q = standOn(m, pose, support);
  Data d(m);
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  PoseResult r;
  r.com = centerOfMass(m, d, q);
  r.l_sole = d.oMf[m.frameIndexOrThrow("l_sole")].p;
  r.r_sole = d.oMf[m.frameIndexOrThrow("r_sole")].p;
  r.l_sole_R = d.oMf[m.frameIndexOrThrow("l_sole")].R;
  r.r_sole_R = d.oMf[m.frameIndexOrThrow("r_sole")].R;
  r.lowest = lowestPoint(m, d);
  r.lowest_l_foot = lowestPoint(m, d, "l_foot");
  r.l_hand = d.oMf[m.frameIndexOrThrow("l_hand_tip")].p;
  r.r_hand = d.oMf[m.frameIndexOrThrow("r_hand_tip")].p;
  return r;
}

void expectWithinLimits(const Model& m, const Pose& pose, const char* what) {
  for (const auto& [name, angle] : pose) {
    const JointLimits& L = m.limits[m.jointIndexOrThrow(name)];
    EXPECT_GE(angle, L.lower) << what << ": " << name;
    EXPECT_LE(angle, L.upper) << what << ": " << name;
  }
}

// ---------------------------------------------------------------------------

TEST(HumanoidModel, JointsAndDimensions) {
  for (bool floating : {false, true}) {
    const Model m = load(floating);
    EXPECT_EQ(m.name, "humanoid26");
    EXPECT_EQ(m.njoints, 26);
    EXPECT_EQ(m.nv, floating ? 32 : 26);
    EXPECT_EQ(m.nq, floating ? 33 : 26);
    EXPECT_EQ(m.nb, floating ? 27 : 26);
    EXPECT_EQ(m.joint_names, jointNames());
    for (JointType t : m.joint_types) EXPECT_EQ(t, JointType::Revolute);
    // 26 moving links + pelvis + imu, head_top, l/r ft, sole, hand_tip frames.
    EXPECT_EQ(static_cast<int>(m.frames.size()), 35);
  }
}

TEST(HumanoidModel, NamedFramesExist) {
  const Model m = load(true);
  for (const char* f : {"pelvis", "imu", "waist", "torso", "neck", "head", "head_top", "l_sole", "r_sole",
                        "l_ft", "r_ft", "l_foot", "r_foot", "l_hand_tip", "r_hand_tip", "l_hand", "r_hand"})
    EXPECT_GE(m.frameIndex(f), 0) << f;
  EXPECT_EQ(m.body_names[0], "pelvis");
  EXPECT_EQ(m.frames[m.frameIndexOrThrow("imu")].body, m.bodyIndex("pelvis"));
}

TEST(HumanoidModel, MassesFromTheDesign) {
  const Model m = load(true);
  double sum = 0.0;
  for (const auto& [name, d] : linkDesign()) {
    sum += d.mass;
    const int b = m.bodyIndex(name);
    ASSERT_GE(b, 0) << name;
    EXPECT_NEAR(m.inertia[b].m, d.mass, 1e-12) << name;  // massless frames add nothing
  }
  EXPECT_EQ(linkDesign().size(), 27u);
  EXPECT_NEAR(sum, 8.0, 1e-12);
  EXPECT_NEAR(m.totalMass(), 8.0, 1e-9);
  EXPECT_NEAR(load(false).totalMass(), 8.0, 1e-9);

  // Legs heavier than arms: 1.70 vs 0.38 kg per side.
  EXPECT_NEAR(m.subtree_mass[m.bodyIndex("l_hip_yaw_link")], 1.70, 1e-12);
  EXPECT_NEAR(m.subtree_mass[m.bodyIndex("l_shoulder")], 0.38, 1e-12);
}

TEST(HumanoidModel, InertiasArePhysicalAndFromTheShapes) {
  const Model m = load(true);
  for (int b = 0; b < m.nb; ++b) {
    const Mat3& I = m.inertia[b].Ic;
    EXPECT_LT((I - I.transpose()).cwiseAbs().maxCoeff(), 1e-15) << m.body_names[b];
    const Vec3 e = Eigen::SelfAdjointEigenSolver<Mat3>(I).eigenvalues();
    EXPECT_GT(e.minCoeff(), 0.0) << m.body_names[b];
    EXPECT_LE(e[2], e[0] + e[1] + 1e-15) << m.body_names[b];
  }
  // Foot: box 0.10 x 0.06 x 0.02, 0.25 kg, centre 0.03 below the ankle.
  const Inertia& foot = m.inertia[m.bodyIndex("l_foot")];
  EXPECT_NEAR(foot.Ic(0, 0), 0.25 * (0.0036 + 0.0004) / 12.0, 1e-15);
  EXPECT_NEAR(foot.Ic(1, 1), 0.25 * (0.0100 + 0.0004) / 12.0, 1e-15);
  EXPECT_NEAR(foot.Ic(2, 2), 0.25 * (0.0100 + 0.0036) / 12.0, 1e-15);
  EXPECT_LT((foot.c - Vec3(0, 0, -0.03)).norm(), 1e-15);
  // Waist: cylinder r 0.025, length 0.02, 0.2 kg.
  const Inertia& waist = m.inertia[m.bodyIndex("waist")];
  EXPECT_NEAR(waist.Ic(0, 0), 0.2 * (3 * 0.025 * 0.025 + 0.02 * 0.02) / 12.0, 1e-15);
  EXPECT_NEAR(waist.Ic(2, 2), 0.2 * 0.025 * 0.025 / 2.0, 1e-15);
}

TEST(HumanoidModel, StandingGeometry) {
  // Fixed base: pelvis at the origin.
  const Model mf = load(false);
  Data df(mf);
  forwardKinematics(mf, df, mf.neutral());
  updateFramePlacements(mf, df);
  const auto zf = [&](const char* f) { return df.oMf[mf.frameIndexOrThrow(f)].p.z(); };
  EXPECT_NEAR(zf("l_sole"), -kBaseHeight, 1e-12);
  EXPECT_NEAR(zf("head_top") - zf("l_sole"), 0.540, 1e-12);  // standing height
  EXPECT_NEAR(zf("head_top") - zf("r_sole"), 0.540, 1e-12);

  // Floating base at the documented height: soles on z = 0, sensors 0.02 above.
  const Model m = load(true);
  VecX q = m.neutral();
  q[2] = kBaseHeight;
  Data d(m);
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  const auto P = [&](const char* f) { return d.oMf[m.frameIndexOrThrow(f)]; };
  EXPECT_LT((P("l_sole").p - Vec3(0, kHipY, 0)).norm(), 1e-12);
  EXPECT_LT((P("r_sole").p - Vec3(0, -kHipY, 0)).norm(), 1e-12);
  EXPECT_LT((P("l_ft").p - Vec3(0, kHipY, 0.02)).norm(), 1e-12);
  EXPECT_LT((P("r_ft").p - Vec3(0, -kHipY, 0.02)).norm(), 1e-12);
  EXPECT_LT((P("head_top").p - Vec3(0, 0, 0.54)).norm(), 1e-12);
  EXPECT_LT((P("l_hand_tip").p - Vec3(0, 0.09, 0.22)).norm(), 1e-12);
  for (const Frame& f : m.frames) EXPECT_LT((d.oMf[m.frameIndexOrThrow(f.name)].R - Mat3::Identity()).norm(), 1e-15);
  ASSERT_EQ(linkCorners().size(), 27u);  // every link with mass has a shape
  EXPECT_NEAR(lowestPoint(m, d), 0.0, 1e-12);  // the soles touch the floor, nothing is below

  // CoM: above the soles' midpoint, at the height from the design table.
  double mz = 0.0;
  for (const auto& [name, ld] : linkDesign()) mz += ld.mass * ld.com_height;
  const Vec3 c = centerOfMass(m, d, q);
  EXPECT_NEAR(c.x(), 0.0, 0.003);
  EXPECT_NEAR(c.y(), 0.0, 1e-12);
  EXPECT_NEAR(c.z(), mz / 8.0, 1e-12);
  EXPECT_NEAR(c.z(), 0.2903875, 1e-12);  // 2.3231 kg m / 8 kg, summed by hand
}

TEST(HumanoidModel, LeftRightMirrorSymmetry) {
  const Model m = load(true);
  // Bodies: mass, CoM and inertia mirrored.
  for (int b = 0; b < m.nb; ++b) {
    const int o = m.bodyIndex(mirrorName(m.body_names[b]));
    ASSERT_GE(o, 0) << m.body_names[b];
    EXPECT_EQ(m.inertia[b].m, m.inertia[o].m);
    EXPECT_LT((m.inertia[b].c - mirrored(m.inertia[o].c)).norm(), 1e-15) << m.body_names[b];
    const Mat3 S = Vec3(1, -1, 1).asDiagonal();
    EXPECT_LT((m.inertia[b].Ic - S * m.inertia[o].Ic * S).norm(), 1e-15) << m.body_names[b];
  }
  // Frames at q = 0 mirrored; limits mirrored.
  Data d(m);
  forwardKinematics(m, d, m.neutral());
  updateFramePlacements(m, d);
  for (const Frame& f : m.frames) {
    const int o = m.frameIndex(mirrorName(f.name));
    ASSERT_GE(o, 0) << f.name;
    EXPECT_LT((d.oMf[m.frameIndexOrThrow(f.name)].p - mirrored(d.oMf[o].p)).norm(), 1e-15) << f.name;
  }
  for (int j = 0; j < m.njoints; ++j) {
    const int o = m.jointIndexOrThrow(mirrorName(m.joint_names[j]));
    const JointLimits &a = m.limits[j], &b = m.limits[o];
    if (flipsUnderMirror(m.joint_names[j])) {
      EXPECT_EQ(a.lower, -b.upper) << m.joint_names[j];
      EXPECT_EQ(a.upper, -b.lower) << m.joint_names[j];
    } else {
      EXPECT_EQ(a.lower, b.lower) << m.joint_names[j];
      EXPECT_EQ(a.upper, b.upper) << m.joint_names[j];
    }
    EXPECT_EQ(a.effort, b.effort);
    EXPECT_EQ(a.velocity, b.velocity);
  }
  // Mirrored configurations give mirrored centres of mass.
  std::mt19937_64 rng(26);
  for (int trial = 0; trial < 10; ++trial) {
    VecX q = randomConfiguration(m, rng);
    q.segment<3>(0).setZero();
    q.segment<4>(3) << 1, 0, 0, 0;
    VecX qm = q;
    for (int j = 0; j < m.njoints; ++j) {
      const int o = m.jointIndexOrThrow(mirrorName(m.joint_names[j]));
      qm[m.jointQ(o)] = (flipsUnderMirror(m.joint_names[j]) ? -1.0 : 1.0) * q[m.jointQ(j)];
    }
    Data d1(m), d2(m);
    const Vec3 c1 = centerOfMass(m, d1, q);
    const Vec3 c2 = centerOfMass(m, d2, qm);
    EXPECT_LT((c1 - mirrored(c2)).norm(), 1e-14);
  }
}

TEST(HumanoidModel, JointLimits) {
  const Model m = load(false);
  for (int j = 0; j < m.njoints; ++j) {
    const JointLimits& L = m.limits[j];
    const std::string& n = m.joint_names[j];
    EXPECT_LE(L.lower, 0.0) << n;  // every limit admits the zero pose
    EXPECT_GE(L.upper, 0.0) << n;
    EXPECT_LT(L.lower, L.upper) << n;
    EXPECT_GE(L.effort, 2.0) << n;
    EXPECT_LE(L.effort, 6.0) << n;
    EXPECT_GE(L.velocity, 6.0) << n;
    EXPECT_LE(L.velocity, 8.0) << n;
  }
  const auto lim = [&](const char* n) { return m.limits[m.jointIndexOrThrow(n)]; };
  // Deep sit, arms to the floor and overhead, kick swing.
  EXPECT_GE(lim("l_knee_pitch").upper, 2.3);
  EXPECT_LE(lim("l_hip_pitch").lower, -2.0);
  EXPECT_GE(lim("l_hip_pitch").upper, 0.5);
  EXPECT_LE(lim("l_shoulder_pitch").lower, -3.0);
}

TEST(HumanoidModel, SitReachPosesKeepTheCoMOverTheFeet) {
  const Model m = load(true);
  for (const auto& [name, pose] : std::vector<std::pair<const char*, Pose>>{
           {"stand", {}}, {"crouch", poseCrouch()}, {"sit_reach", poseSitReach()}}) {
    expectWithinLimits(m, pose, name);
    const PoseResult r = evaluate(m, pose, "l_sole");
    // Both soles flat on the floor, 0.09 m apart.
    EXPECT_LT((r.r_sole - Vec3(0, -2 * kHipY, 0)).norm(), 1e-12) << name;
    EXPECT_LT((r.l_sole_R - Mat3::Identity()).norm(), 1e-12) << name;
    EXPECT_LT((r.r_sole_R - Mat3::Identity()).norm(), 1e-12) << name;
    // CoM over the soles, near their midpoint.
    const Vec3 mid = 0.5 * (r.l_sole + r.r_sole);
    EXPECT_LT(std::abs(r.com.x() - mid.x()), 0.01) << name;
    EXPECT_LT(std::abs(r.com.y() - mid.y()), 1e-12) << name;
    EXPECT_GE(r.lowest, -1e-12) << name;
    std::printf("%-10s com - mid (%+.4f, %+.4f) com z %.4f  lowest %+.1e  hands z %.4f\n", name,
                r.com.x() - mid.x(), r.com.y() - mid.y(), r.com.z(), r.lowest, r.l_hand.z());
  }
  const PoseResult sit = evaluate(m, poseSitReach(), "l_sole");
  EXPECT_LT(sit.com.z(), 0.17);  // a deep sit: standing CoM height 0.29
  for (const Vec3& h : {sit.l_hand, sit.r_hand}) {
    EXPECT_GT(h.z(), 0.0);  // hands near the floor, in front of the toes
    EXPECT_LT(h.z(), 0.04);
    EXPECT_GT(h.x(), kSoleHalfX);
  }
}

TEST(HumanoidModel, KickPosesKeepTheCoMOverTheRightSole) {
  const Model m = load(true);
  for (const auto& [name, pose] : std::vector<std::pair<const char*, Pose>>{{"kick_shift", poseKickShift()},
                                                                            {"kick_lift", poseKickLift()},
                                                                            {"kick_back", poseKickBack()},
                                                                            {"kick_pass", poseKickPass()},
                                                                            {"kick_front", poseKickFront()}}) {
    expectWithinLimits(m, pose, name);
    const PoseResult r = evaluate(m, pose, "r_sole");
    EXPECT_LT(r.r_sole.norm(), 1e-12);
    // CoM inside the right sole rectangle with at least 1 cm to spare.
    EXPECT_LT(std::abs(r.com.x()), kSoleHalfX - 0.01) << name;
    EXPECT_LT(std::abs(r.com.y()), kSoleHalfY - 0.01) << name;
    EXPECT_GE(r.lowest, -1e-12) << name;
    std::printf("%-10s com - r_sole (%+.4f, %+.4f) com z %.4f  left foot lowest %.4f  left sole (%+.3f, %+.3f, %.3f)\n",
                name, r.com.x(), r.com.y(), r.com.z(), r.lowest_l_foot, r.l_sole.x(), r.l_sole.y(), r.l_sole.z());
    if (std::string(name) == "kick_shift") {
      // Still in double support: the left sole flat on the floor.
      EXPECT_NEAR(r.l_sole.z(), 0.0, 1e-12);
      EXPECT_LT((r.l_sole_R - Mat3::Identity()).norm(), 1e-12);
    } else {
      EXPECT_GT(r.lowest_l_foot, 0.02) << name;  // the left foot is off the floor
    }
  }
  // A full swing: the left sole travels from 0.2 m behind to 0.2 m ahead.
  EXPECT_LT(evaluate(m, poseKickBack(), "r_sole").l_sole.x(), -0.19);
  EXPECT_GT(evaluate(m, poseKickFront(), "r_sole").l_sole.x(), 0.19);
}

// Between consecutive key poses (linear interpolation of the angles) the CoM
// stays over the support and nothing goes through the floor.
TEST(HumanoidModel, KeyPoseTransitionsStaySupported) {
  const Model m = load(true);
  const auto blend = [](const Pose& a, const Pose& b, double s) {
    Pose out;
    for (const auto& [k, v] : a) out[k] += (1 - s) * v;
    for (const auto& [k, v] : b) out[k] += s * v;
    return out;
  };
  const std::vector<Pose> sit = {{}, poseCrouch(), poseSitReach()};
  for (size_t i = 0; i + 1 < sit.size(); ++i)
    for (int k = 0; k <= 10; ++k) {
      const PoseResult r = evaluate(m, blend(sit[i], sit[i + 1], k / 10.0), "l_sole");
      EXPECT_LT(std::abs(r.com.x()), kSoleHalfX - 0.01) << i << " " << k;
      EXPECT_NEAR(r.r_sole.z(), 0.0, 1e-12);
      EXPECT_GE(r.lowest, -1e-12) << i << " " << k;
    }
  // Weight shift, both feet flat: the CoM moves from the midpoint to the right sole.
  for (int k = 0; k <= 10; ++k) {
    const PoseResult r = evaluate(m, blend({}, poseKickShift(), k / 10.0), "r_sole");
    EXPECT_NEAR(r.l_sole.z(), 0.0, 1e-12) << k;
    EXPECT_LT((r.l_sole_R - Mat3::Identity()).norm(), 1e-12) << k;
    EXPECT_LT(std::abs(r.com.x()), 0.01) << k;
    EXPECT_GT(r.com.y(), -kSoleHalfY) << k;
    EXPECT_LT(r.com.y(), r.l_sole.y()) << k;
    EXPECT_GE(r.lowest, -1e-12) << k;
  }
  const std::vector<Pose> kick = {poseKickShift(), poseKickLift(), poseKickBack(), poseKickPass(),
                                  poseKickFront(), poseKickLift(), poseKickShift()};
  for (size_t i = 0; i + 1 < kick.size(); ++i)
    for (int k = 0; k <= 10; ++k) {
      const PoseResult r = evaluate(m, blend(kick[i], kick[i + 1], k / 10.0), "r_sole");
      EXPECT_LT(std::abs(r.com.x()), kSoleHalfX - 0.01) << i << " " << k;
      EXPECT_LT(std::abs(r.com.y()), kSoleHalfY - 0.01) << i << " " << k;
      EXPECT_GE(r.lowest, -1e-12) << i << " " << k;
    }
}

// The keyframes printed in docs/robots.md are the ones checked here.
TEST(HumanoidModel, DocumentedKeyPosesAreTheTestedOnes) {
  const std::string doc = readWhole(std::string(FULCRUM_SOURCE_DIR) + "/docs/robots.md");
  ASSERT_FALSE(doc.empty());
  const size_t a = doc.find("```json\n");
  ASSERT_NE(a, std::string::npos);
  const size_t b = doc.find("```", a + 8);
  ASSERT_NE(b, std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(doc.substr(a + 8, b - a - 8));
  const std::map<std::string, std::map<std::string, Pose>> want = {
      {"sit_pick_stand", {{"stand", {}}, {"crouch", poseCrouch()}, {"sit_reach", poseSitReach()}}},
      {"kick",
       {{"kick_shift", poseKickShift()}, {"kick_lift", poseKickLift()}, {"kick_back", poseKickBack()},
        {"kick_pass", poseKickPass()}, {"kick_front", poseKickFront()}}}};
  const Model m = load(false);
  ASSERT_EQ(j.size(), want.size());
  for (const auto& [group, poses] : want) {
    ASSERT_TRUE(j.contains(group)) << group;
    ASSERT_EQ(j[group].size(), poses.size()) << group;
    for (const auto& [name, pose] : poses) {
      ASSERT_TRUE(j[group].contains(name)) << name;
      Pose got;
      for (const auto& [joint, angle] : j[group][name].items()) {
        EXPECT_GE(m.jointIndex(joint), 0) << name << ": " << joint;
        got[joint] = angle.get<double>();
      }
      EXPECT_EQ(got, pose) << name;
    }
  }
}

// The model is self-contained: no meshes or package:// paths, nothing from the
// shared robot folder, so it loads whether or not ../shared/robots exists.
TEST(HumanoidModel, NeedsNoSharedRobots) {
  const std::string text = readWhole(kHumanoid);
  ASSERT_FALSE(text.empty()) << kHumanoid;
  EXPECT_EQ(text.find("filename="), std::string::npos);
  EXPECT_EQ(text.find("package://"), std::string::npos);
  EXPECT_EQ(text.find("<mesh"), std::string::npos);
  namespace fs = std::filesystem;
  const std::string shared = fs::weakly_canonical(fs::path(sharedRobots())).string();
  EXPECT_NE(fs::weakly_canonical(fs::path(kHumanoid)).string().rfind(shared, 0), 0u);
  EXPECT_NO_THROW(robots::loadUrdfString(text, "humanoid26.urdf", {true}));
}

// `fulcrum info` loads it, fixed and floating.
TEST(HumanoidModel, FulcrumInfoLoadsIt) {
  for (bool floating : {false, true}) {
    std::vector<std::string> args = {"info", kHumanoid, "--json"};
    if (floating) args.push_back("--floating");
    const CliRun r = runCli(args);
    ASSERT_TRUE(r.exited && r.status == 0) << r.err;
    EXPECT_EQ(r.err, "");
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["name"], "humanoid26");
    EXPECT_EQ(j["base"], floating ? "floating" : "fixed");
    EXPECT_EQ(j["links"], 35);
    EXPECT_EQ(j["bodies"], floating ? 27 : 26);
    EXPECT_EQ(j["nq"], floating ? 33 : 26);
    EXPECT_EQ(j["nv"], floating ? 32 : 26);
    EXPECT_NEAR(j["mass"].get<double>(), 8.0, 1e-9);
    EXPECT_NEAR(j["height"].get<double>(), 0.54, 1e-12);  // sole frames to head_top
    EXPECT_EQ(j["joints"].size(), 26u);
    EXPECT_TRUE(j["warnings"].empty());
  }
}

// urdfdom's own checker accepts the file (skipped when check_urdf is absent).
TEST(HumanoidModel, CheckUrdfAccepts) {
  std::string tool;
  for (const char* p : {"/usr/bin/check_urdf", "/usr/local/bin/check_urdf"})
    if (std::filesystem::exists(p)) tool = p;
  if (tool.empty()) GTEST_SKIP() << "check_urdf not installed (package liburdfdom-tools)";
  const std::string cmd = "timeout -s KILL 60 " + tool + " " + shellQuote(kHumanoid) + " </dev/null 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, pipe)) out += buf;
  const int status = pclose(pipe);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("Successfully Parsed XML"), std::string::npos) << out;
  EXPECT_NE(out.find("root Link: pelvis"), std::string::npos) << out;
}

}  // namespace
}  // namespace fulcrum::test
