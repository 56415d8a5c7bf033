// The paper's humanoid experiments in closed loop (§3.2), on the project's
// 26-DOF humanoid (robots/models/humanoid26.urdf, floating, 8 kg): every joint
// but the balancing ankles is position-servoed along minimum-jerk keyframes;
// the support ankles' velocity servos are driven by BalanceController.
//  - Sit down, reach to the floor, stand up: both feet on the ground, pitch
//    balance on both ankles "in the same manner" (Fig. 14).
//  - Kick: on the right leg alone, the left leg swings back and forward while
//    the right ankle balances pitch and roll (Fig. 15).
#include <cmath>
#include <cstdio>
#include <memory>

#include "fulcrum/control/balance_controller.h"
#include "fulcrum/sim/world.h"
#include "fulcrum/control/trajectory.h"
#include "fulcrum/engine/centroidal.h"
#include "fulcrum/engine/kinematics.h"
#include "fulcrum/robots/urdf_loader.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

using control::BalanceController;
using control::BalanceControllerConfig;
using control::Keyframe;

constexpr double kMass = 8.0;                 // docs/robots.md
constexpr double kSoleLength = 0.10, kSoleWidth = 0.06;
constexpr double kSoleY = 0.045;              // sole centres at y = +-0.045
constexpr double kPoleA = 6.0, kPoleB = 12.0; // balance poles [rad/s]
constexpr double kAnkleJ = 0.2;               // ankle servos: J = 0.2 kg m^2, K = J/T = 50 N m s/rad
constexpr double kArmature = 0.005;           // every servo's reflected rotor inertia [kg m^2]

// Runs the whole loop: the trajectory writes the position servos, then the
// balance controller the ankles' velocity servos.
class WholeBody : public sim::Controller {
 public:
  WholeBody(BalanceController& b, control::TrajectoryCommander& t) : b_(b), t_(t) {}
  void update(const sim::SensorReadings& s, sim::Commands& c) override {
    t_.write(s.t, c);
    b_.update(s, c);
  }
  std::size_t stateSize() const override { return b_.stateSize(); }
  void saveState(double* out) const override { b_.saveState(out); }
  void restoreState(const double* in) override { b_.restoreState(in); }

 private:
  BalanceController& b_;
  control::TrajectoryCommander& t_;
};

struct Result {
  double max_com_x = 0, max_com_y = 0;  // CoM offset from the support centre (truth, world)
  double min_base_z = 1e9;
  double lift_time = 0;                 // support soles not fully in contact [s]
  double swing_touch_time = 0;          // the swing foot touching the ground [s]
  bool fell = false;
  Vec3 end_rG = Vec3::Zero(), end_L = Vec3::Zero();
  Vec3 sigma_l = Vec3::Zero(), sigma_r = Vec3::Zero();
  bool equal_split = true;              // double support: both feet asked the same
};

Model humanoid() { return robots::loadUrdf(std::string(FULCRUM_SOURCE_DIR) + "/robots/models/humanoid26.urdf", true); }

Keyframe pose(double t, std::vector<control::JointAngle> a) { return Keyframe{t, std::move(a)}; }

Result run(bool single, const std::vector<Keyframe>& keys, const std::vector<std::pair<std::string, double>>& start,
           double duration) {
  Model m = humanoid();
  std::vector<sim::SoleSpec> soles(2);
  soles[0].name = soles[0].frame = "l_sole";
  soles[1].name = soles[1].frame = "r_sole";
  for (auto& s : soles) {
    s.length = kSoleLength;
    s.width = kSoleWidth;
  }
  const std::vector<std::string> balancing =
      single ? std::vector<std::string>{"r_ankle_pitch", "r_ankle_roll"} : std::vector<std::string>{"l_ankle_pitch", "r_ankle_pitch"};
  std::vector<sim::ActuatorSpec> acts;
  for (int j = 0; j < m.njoints; ++j) {
    sim::ActuatorSpec a;
    a.joint = m.joint_names[j];
    a.armature = kArmature;
    const bool bal = std::find(balancing.begin(), balancing.end(), a.joint) != balancing.end();
    a.mode = bal ? sim::ActuatorMode::Velocity : sim::ActuatorMode::Position;
    if (bal) a.inertia = kAnkleJ;
    acts.push_back(a);
  }
  VecX q0j = VecX::Zero(m.njoints);
  for (const auto& [name, v] : start) q0j[m.jointIndexOrThrow(name)] = v;
  const control::JointTrajectory traj(m, keys, control::Interpolation::MinimumJerk, q0j);

  // Place the base so the support sole(s) stand flat on the floor, sunk to the static depth.
  VecX q = m.neutral();
  for (int j = 0; j < m.njoints; ++j) q[m.jointQ(j)] = q0j[j];
  Data d(m);
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  Transform Xs = d.oMf[m.frameIndexOrThrow(single ? "r_sole" : "l_sole")];
  if (!single) Xs.p.y() -= kSoleY;  // the midpoint between the soles
  const Transform Xb = Xs.inverse();
  const double sink = kMass * 9.81 / ((single ? 4 : 8) * sim::ContactParams().stiffness);
  const Quat Qb(Xb.R);
  q.head<3>() = Xb.p - Vec3(0, 0, sink);
  q.segment<4>(3) << Qb.w(), Qb.x(), Qb.y(), Qb.z();
  centerOfMass(m, d, q);
  const double h = Xs.inverse().actPoint(d.com).z();

  sim::World w(m, std::make_shared<sim::StaticGround>(), soles, acts, sim::WorldConfig{}, {"l_ft", "r_ft"});
  control::TrajectoryCommander tc(traj, w.model(), w.robotInterface().actuators);
  BalanceControllerConfig c;
  if (single) {
    c.support = {{"r_sole", "r_ankle_pitch", "r_ankle_roll"}};
  } else {
    c.support = {{"l_sole", "l_ankle_pitch", ""}, {"r_sole", "r_ankle_pitch", ""}};
    c.roll = false;  // the paper: pitch only, "the robot was stable around x-axis"
  }
  c.gains = control::BalanceGains::fromPoles(kMass, h, 9.81, kPoleA, kPoleB);
  BalanceController bc(w.model(), w.robotInterface(), c);
  WholeBody whole(bc, tc);
  w.setController(&whole);
  w.reset(q, VecX::Zero(w.model().nv));

  Result r;
  r.sigma_l = single ? Vec3::Zero() : bc.signs()[0];
  r.sigma_r = single ? bc.signs()[0] : bc.signs()[1];
  Data truth(w.model());
  const int lsole = w.model().frameIndex("l_sole"), rsole = w.model().frameIndex("r_sole");
  const double z0 = q[2];
  const long n = std::lround(duration / w.config().dt);
  for (long k = 0; k < n; ++k) {
    w.stepOrThrow();
    const auto& ws = w.soleWrenches();
    const bool lifted = ws[1].points_in_contact < 4 || (!single && ws[0].points_in_contact < 4);
    if (lifted) r.lift_time += w.config().dt;
    if (single && ws[0].points_in_contact > 0) r.swing_touch_time += w.config().dt;
    if (!single) {  // the same pitch moment asked of both feet (each in its sole's axes)
      const double a = bc.last().foot_tau_desired[0].y(), b = bc.last().foot_tau_desired[1].y();
      if (std::abs(a - b) > 1e-9 * std::max(1.0, std::abs(a))) r.equal_split = false;
    }
    // The truth, not the estimate: CoM against the support soles' centres.
    forwardKinematics(w.model(), truth, w.state().q);
    updateFramePlacements(w.model(), truth);
    centerOfMass(w.model(), truth, w.state().q);
    const Vec3 centre = single ? truth.oMf[rsole].p : 0.5 * (truth.oMf[lsole].p + truth.oMf[rsole].p);
    r.max_com_x = std::max(r.max_com_x, std::abs(truth.com.x() - centre.x()));
    r.max_com_y = std::max(r.max_com_y, std::abs(truth.com.y() - centre.y()));
    r.min_base_z = std::min(r.min_base_z, w.state().q[2]);
    if (w.state().q[2] < 0.3 * z0) r.fell = true;
  }
  r.end_rG = bc.last().state.r_G;
  r.end_L = bc.last().state.L;
  std::printf("%s: CoM offset max |x| %.4f |y| %.4f m, min base z %.4f m, support lift %.4f s, swing touch %.4f s, "
              "end |r_G| %.2e m |L| %.2e\n",
              single ? "kick" : "sit", r.max_com_x, r.max_com_y, r.min_base_z, r.lift_time, r.swing_touch_time,
              r.end_rG.head<2>().norm(), r.end_L.head<2>().norm());
  return r;
}

// Fig. 14: stand, crouch, sit with the hands near the floor, hold, back up.
// The ankles are not in the keyframes: they balance (their angle follows).
TEST(BalanceHumanoid, SitsDownReachesTheFloorAndStandsUp) {
  auto legs = [](double hip, double knee, double waist, double shoulder) {
    return std::vector<control::JointAngle>{{"l_hip_pitch", hip},  {"r_hip_pitch", hip},   {"l_knee_pitch", knee},
                                            {"r_knee_pitch", knee}, {"waist_pitch", waist}, {"l_shoulder_pitch", shoulder},
                                            {"r_shoulder_pitch", shoulder}};
  };
  const std::vector<Keyframe> keys = {pose(0.5, legs(0, 0, 0, 0)),        pose(2.0, legs(-0.8, 1.4, 0.3, -0.3)),
                                      pose(3.5, legs(-1.6, 2.3, 1.3, -1.6)), pose(4.5, legs(-1.6, 2.3, 1.3, -1.6)),
                                      pose(6.0, legs(-0.8, 1.4, 0.3, -0.3)), pose(7.5, legs(0, 0, 0, 0))};
  const Result r = run(false, keys, {}, 8.5);
  EXPECT_EQ(r.sigma_l.y(), 1.0);  // the foot is the ankle's child, axis +y along the sole's y
  EXPECT_EQ(r.sigma_r.y(), 1.0);
  EXPECT_TRUE(r.equal_split);
  EXPECT_FALSE(r.fell);
  EXPECT_LT(r.min_base_z, 0.17);  // it did sit: the pelvis went from 0.32 m down below 0.17 m
  EXPECT_EQ(r.lift_time, 0.0);    // both soles fully on the ground throughout
  // CoM over the feet throughout: within 5 mm of the soles' midpoint in x (soles
  // +-50 mm), on the midline in y.
  EXPECT_LT(r.max_com_x, 0.005);
  EXPECT_LT(r.max_com_y, 1e-6);
  EXPECT_LT(r.end_rG.head<2>().norm(), 2e-3);  // back upright
}

// Fig. 15: weight on the right leg (hips and ankle rolls 0.25 rad, left leg
// lifted), the left leg swings back (0.4 s) and forward (0.7 s) and returns;
// waist and arms swing against it for looks. 3D balance with the right ankle.
TEST(BalanceHumanoid, KicksOnOneLegBalancingWithThatAnkle) {
  const std::vector<std::pair<std::string, double>> shift = {
      {"l_hip_roll", 0.25},   {"r_hip_roll", 0.25},   {"l_ankle_roll", -0.25}, {"r_shoulder_roll", -0.3},
      {"l_hip_pitch", -0.5},  {"l_knee_pitch", 1.0},  {"l_ankle_pitch", -0.5}};
  auto with = [&](double t, std::vector<std::pair<std::string, double>> extra) {
    std::vector<std::pair<std::string, double>> all = shift;
    for (const auto& e : extra) {
      bool found = false;
      for (auto& a : all)
        if (a.first == e.first) a.second = e.second, found = true;
      if (!found) all.push_back(e);
    }
    Keyframe k{t, {}};
    for (const auto& [j, v] : all) k.angles.push_back({j, v});
    return k;
  };
  const std::vector<Keyframe> keys = {
      with(0.5, {}),
      with(0.9, {{"l_hip_pitch", 0.5}, {"l_knee_pitch", 1.2}, {"l_ankle_pitch", 0.0}, {"waist_pitch", 0.2},
                 {"l_shoulder_pitch", -0.6}, {"r_shoulder_pitch", 0.6}}),
      with(1.2, {{"l_hip_pitch", -0.3}, {"l_knee_pitch", 1.3}, {"l_ankle_pitch", -0.4}}),
      with(1.6, {{"l_hip_pitch", -1.0}, {"l_knee_pitch", 0.1}, {"l_ankle_pitch", 0.3}, {"waist_pitch", -0.3},
                 {"l_shoulder_pitch", 0.6}, {"r_shoulder_pitch", -0.6}}),
      with(2.3, {}), with(3.0, {})};
  std::vector<std::pair<std::string, double>> start = shift;
  start.push_back({"r_ankle_roll", -0.25});
  const Result r = run(true, keys, start, 3.5);
  EXPECT_EQ(r.sigma_r.x(), 1.0);
  EXPECT_EQ(r.sigma_r.y(), 1.0);
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.swing_touch_time, 0.0);  // the kicking foot never touches the ground
  EXPECT_EQ(r.lift_time, 0.0);         // the support sole stays fully on the ground
  // CoM inside the right sole throughout (half-sizes 50 x 30 mm), with margin.
  EXPECT_LT(r.max_com_x, 0.03);
  EXPECT_LT(r.max_com_y, 0.01);
  EXPECT_LT(r.end_rG.head<2>().norm(), 3e-3);
}

}  // namespace
}  // namespace fulcrum::test
