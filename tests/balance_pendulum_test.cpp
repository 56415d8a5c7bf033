// The paper's pendulum experiments in closed loop (control/balance_controller.h):
// the double inverted pendulum with a foot (robots/models/paper_pendulum.urdf,
// floating, its foot on the penalty sole, k_e = 200 N m/rad) with the hip's
// geared velocity servo driven by the contact-torque controller.
#include <cmath>
#include <cstdio>
#include <memory>

#include "alloc_counter.h"
#include "fulcrum/control/balance_controller.h"
#include "fulcrum/sim/world.h"
#include "fulcrum/engine/centroidal.h"
#include "fulcrum/engine/kinematics.h"
#include "fulcrum/engine/rnea.h"
#include "fulcrum/robots/urdf_loader.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

using control::BalanceController;
using control::BalanceControllerConfig;
using control::TorqueController;

constexpr double kMass = 13.5;
constexpr double kCogHeight = 0.29;                  // from the URDF's header
constexpr double kG = 9.81;
constexpr double kArmature = 0.01;                  // the hip servo's reflected rotor inertia [kg m^2]

struct Pendulum {
  std::unique_ptr<sim::World> world;
  std::unique_ptr<BalanceController> ctrl;
  // Per physics step.
  std::vector<double> t, tau_d, tau, hip, foot_pitch, zmp_x, L, rG;
  std::vector<int> points;  // sole points in contact
};

std::unique_ptr<sim::World> makeWorld(std::shared_ptr<const sim::Ground> ground = std::make_shared<sim::StaticGround>()) {
  Model m = robots::loadUrdf(std::string(FULCRUM_SOURCE_DIR) + "/robots/models/paper_pendulum.urdf", true);
  sim::SoleSpec sole;
  sole.name = "sole";
  sole.frame = "sole";
  sole.length = 0.1;
  sole.width = 0.05;
  sim::ActuatorSpec hip;
  hip.joint = "hip";
  hip.mode = sim::ActuatorMode::Velocity;
  hip.armature = kArmature;
  return std::make_unique<sim::World>(std::move(m), ground, std::vector<sim::SoleSpec>{sole},
                                      std::vector<sim::ActuatorSpec>{hip}, sim::WorldConfig{},
                                      std::vector<std::string>{"ft"});
}

BalanceControllerConfig config(TorqueController kind, bool balance) {
  BalanceControllerConfig c;
  c.support = {{"sole", "hip", ""}};
  c.kind = kind;
  c.balance = balance;
  c.roll = false;
  c.gains = control::BalanceGains::fromPoles(kMass, kCogHeight, kG, 4.0, 8.0);
  return c;
}

// Upright at rest, the sole pressed to its static depth; hip angle q_hip, base pitch.
void resetUpright(sim::World& w, double hip, double pitch = 0.0, double hip_rate = 0.0) {
  VecX q = w.model().neutral(), v = VecX::Zero(w.model().nv);
  q[2] = -kMass * kG / (4.0 * 2.0e4);
  q[3] = std::cos(0.5 * pitch);
  q[5] = std::sin(0.5 * pitch);
  q[7] = hip;
  v[6] = hip_rate;
  w.reset(q, v);
}

void run(Pendulum& p, double seconds, std::function<void(long)> before_step = nullptr) {
  sim::World& w = *p.world;
  const long n = static_cast<long>(std::lround(seconds / w.config().dt));
  for (long k = 0; k < n; ++k) {
    if (before_step) before_step(k);
    w.stepOrThrow();
    const auto& s = p.ctrl->last();
    p.t.push_back(w.state().t);
    p.tau_d.push_back(s.foot_tau_desired[0].y());
    p.tau.push_back(s.foot_tau_measured[0].y());
    p.hip.push_back(w.state().q[7]);
    const Quat Q(w.state().q[3], w.state().q[4], w.state().q[5], w.state().q[6]);
    p.foot_pitch.push_back(std::atan2(-(Q.toRotationMatrix())(2, 0), (Q.toRotationMatrix())(0, 0)));
    p.zmp_x.push_back(w.sensors().ft[0].zmp_sole.x());
    p.L.push_back(s.state.L.y());
    p.rG.push_back(s.state.r_G.x());
    p.points.push_back(w.soleWrenches()[0].points_in_contact);
  }
}

Pendulum makePendulum(TorqueController kind, bool balance, std::vector<control::TorqueOffset> offsets = {},
                      std::shared_ptr<const sim::Ground> ground = std::make_shared<sim::StaticGround>()) {
  Pendulum p;
  p.world = makeWorld(ground);
  BalanceControllerConfig c = config(kind, balance);
  c.offsets = std::move(offsets);
  p.ctrl = std::make_unique<BalanceController>(p.world->model(), p.world->robotInterface(), c);
  p.world->setController(p.ctrl.get());
  return p;
}

// A horizontal push at the top of the upper link: force fx [N] during `steps` steps from step k0.
std::function<void(long)> push(sim::World& w, long k0, long steps, double fx) {
  const int top = w.model().frameIndex("top");
  return [&w, top, k0, steps, fx](long k) {
    if (k < k0 || k >= k0 + steps) return;
    const Frame& F = w.model().frames[top];
    const Vec3 lever = w.data().oMi[F.body].R * F.placement.p;  // top - body origin
    const Vec3 f(fx, 0.0, 0.0);
    w.applyExternalWrench(F.body, forceAtOffset(lever, f));
  };
}

// Value of series y when series x first reaches `level` (linear interpolation).
double whenReaches(const std::vector<double>& x, const std::vector<double>& y, double level) {
  for (size_t k = 1; k < x.size(); ++k)
    if ((x[k - 1] - level) * (x[k] - level) <= 0.0 && x[k] != x[k - 1]) {
      const double a = (level - x[k - 1]) / (x[k] - x[k - 1]);
      return y[k - 1] + a * (y[k] - y[k - 1]);
    }
  return std::nan("");
}

// A 2 N m step in the desired moment on the robot at t = 0.5 s while the
// balance controller runs. The pendulum settles leaning where gravity balances
// the offset: M g r_Gx + 2 - k_vx r_Gx = 0 (eq. 11 with L = 0), so
// r_Gx = 2 / (k_vx - M g), and the sole's moment on the ground is M g r_Gx.
TEST(BalancePendulum, TwoDofTracksATorqueStepWithoutSteadyStateError) {
  const double step = 2.0;
  double rms[2] = {0, 0};
  for (TorqueController kind : {TorqueController::OneDof, TorqueController::TwoDof}) {
    Pendulum p = makePendulum(kind, true, {{0.5, Vec3(0.0, step, 0.0)}});
    resetUpright(*p.world, 0.0);
    run(p, 5.0);
    double rise = -1.0, ss = 0.0;
    int n = 0;
    for (size_t k = 0; k < p.t.size(); ++k) {
      const double e = p.tau[k] - p.tau_d[k];
      if (p.t[k] > 0.5 + 1e-9 && rise < 0.0 && std::abs(e) < 0.1 * step) rise = p.t[k] - 0.5;
      if (p.t[k] > 0.5 && p.t[k] <= 1.5) {
        ss += e * e;
        ++n;
      }
    }
    rms[kind == TorqueController::TwoDof] = std::sqrt(ss / n);
    if (kind == TorqueController::OneDof) continue;
    const control::BalanceGains g = config(kind, true).gains;
    const double rG = step / (g.k_vx - kMass * kG);
    std::printf("2DOF: 90%% rise %.4f s, rms error over 1 s %.4f N m, final error %.2e N m, r_Gx %.6f m (expected %.6f)\n",
                rise, rms[1], p.tau.back() - p.tau_d.back(), p.rG.back(), rG);
    EXPECT_GT(rise, 0.0);
    EXPECT_LT(rise, 0.1);                                      // measured 0.037 s
    EXPECT_LT(std::abs(p.tau.back() - p.tau_d.back()), 1e-5);  // no steady-state error
    EXPECT_NEAR(p.rG.back(), rG, 1e-5 * rG * 100);             // 0.1 %
    EXPECT_NEAR(p.tau.back(), kMass * kG * rG, 1e-3 * kMass * kG * rG);
    EXPECT_LT(std::abs(p.L.back()), 1e-5);
  }
  std::printf("rms tracking error over the second after the step: 1DOF %.4f, 2DOF %.4f N m\n", rms[0], rms[1]);
  EXPECT_LT(rms[1], rms[0]);  // measured 0.195 vs 0.246 N m: on a still floor the two are close
}

// tau_d = 0 throughout (balance off): the pendulum falls from a 0.1 rad hip
// lean, the servo letting the upper link go. The sole's moment is what the loop
// fails to keep at zero; at the same lean (hip at 0.2 rad) it is compared
// between the controllers. (The 2DOF loop cannot keep it at zero: the fall is
// an environment motion growing like e^{6 t}, where |G2/k_e| = 0.017 for 2DOF;
// docs/control.md.)
TEST(BalancePendulum, ZeroDesiredTorqueFallUnwantedTorque) {
  double tau_at[2], zmp_at[2];
  for (TorqueController kind : {TorqueController::OneDof, TorqueController::TwoDof}) {
    Pendulum p = makePendulum(kind, false);
    resetUpright(*p.world, 0.1);
    run(p, 0.8);
    const int i = kind == TorqueController::TwoDof;
    for (size_t k = 0; k < p.t.size(); ++k) ASSERT_EQ(p.tau_d[k], 0.0);
    tau_at[i] = whenReaches(p.hip, p.tau, 0.2);
    zmp_at[i] = whenReaches(p.hip, p.zmp_x, 0.2);
    double foot = 0.0;
    for (size_t k = 0; k < p.t.size() && p.hip[k] < 0.2; ++k) foot = std::max(foot, std::abs(p.foot_pitch[k]));
    std::printf("%s: largest foot pitch before the hip reaches 0.2 rad: %.4f rad\n", i ? "2DOF" : "1DOF", foot);
    if (i) EXPECT_LT(foot, 0.005);  // 2DOF: the foot stays flat on the sole springs (< 5 mrad)
  }
  std::printf("at hip = 0.2 rad: sole moment 1DOF %.4f, 2DOF %.4f N m; ZMP 1DOF %.4f, 2DOF %.4f m\n", tau_at[0],
              tau_at[1], zmp_at[0], zmp_at[1]);
  ASSERT_TRUE(std::isfinite(tau_at[0]) && std::isfinite(tau_at[1]));
  EXPECT_LT(tau_at[1], 0.25 * tau_at[0]);                   // measured 0.47 vs 2.25 N m
  EXPECT_LT(std::abs(zmp_at[1]), 0.005);                     // ZMP within 5 mm of the centre (sole half-length 50 mm)
  EXPECT_GT(std::abs(zmp_at[0]), 3.0 * std::abs(zmp_at[1]));
}

// A 25 N push for 20 ms at the top of the upper link (0.5 N s): the balance
// controller brings L and r_G back to zero; without it the pendulum falls.
TEST(BalancePendulum, RecoversFromAPush) {
  for (bool balance : {true, false}) {
    Pendulum p = makePendulum(TorqueController::TwoDof, balance);
    resetUpright(*p.world, 0.0);
    run(p, 4.0, push(*p.world, 2000, 80, 25.0));
    double peak_L = 0.0, peak_r = 0.0;
    for (size_t k = 0; k < p.t.size(); ++k) {
      peak_L = std::max(peak_L, std::abs(p.L[k]));
      peak_r = std::max(peak_r, std::abs(p.rG[k]));
    }
    std::printf("balance %s: peak |L_y| %.4f, |r_Gx| %.4f; at 4 s L_y %.2e, r_Gx %.2e\n", balance ? "on" : "off", peak_L,
                peak_r, p.L.back(), p.rG.back());
    if (balance) {
      EXPECT_GT(peak_L, 0.2);  // the push did something (impulse 0.5 N s at 0.52 m: 0.26 N m s)
      EXPECT_LT(std::abs(p.L.back()), 1e-3 * peak_L);
      EXPECT_LT(std::abs(p.rG.back()), 1e-3 * peak_r);
      EXPECT_LT(peak_r, 0.02);
    } else {
      EXPECT_GT(peak_r, 0.1);  // fell
    }
  }
}

// The paper's Figs. 9-11: the floor tilts +-15 deg at 1 Hz about the sole's
// y axis; the balance loop runs on either torque controller. Following the floor
// is an environment motion q_e of amplitude 0.26 rad at 1 Hz: |G2| q_e is about
// 1.2 N m (2DOF) and 5.5 N m (1DOF) of unwanted moment, against the sole's
// capacity M g * 0.05 = 6.6 N m.
TEST(BalancePendulum, MovingFloorTwoDofKeepsTheFootDown) {
  double rms[2], lift[2], zmp[2], rg[2];
  for (TorqueController kind : {TorqueController::OneDof, TorqueController::TwoDof}) {
    auto floor = std::make_shared<sim::TiltingGround>(Vec3::UnitY(), Vec3::Zero(), 15.0 * M_PI / 180.0, 1.0);
    Pendulum p = makePendulum(kind, true, {}, floor);
    resetUpright(*p.world, 0.0);
    run(p, 5.0);
    const int i = kind == TorqueController::TwoDof;
    double se = 0.0;
    lift[i] = zmp[i] = rg[i] = 0.0;
    for (size_t k = 0; k < p.t.size(); ++k) {
      se += (p.tau[k] - p.tau_d[k]) * (p.tau[k] - p.tau_d[k]);
      if (p.points[k] < 4) lift[i] += p.world->config().dt;
      zmp[i] = std::max(zmp[i], std::abs(p.zmp_x[k]));
      rg[i] = std::max(rg[i], std::abs(p.rG[k]));
    }
    rms[i] = std::sqrt(se / static_cast<double>(p.t.size()));
  }
  std::printf("moving floor: torque rms error 1DOF %.3f, 2DOF %.3f N m; foot lift 1DOF %.3f s, 2DOF %.3f s; "
              "max ZMP offset 1DOF %.4f, 2DOF %.4f m; max |r_Gx| 1DOF %.4f, 2DOF %.4f m\n",
              rms[0], rms[1], lift[0], lift[1], zmp[0], zmp[1], rg[0], rg[1]);
  EXPECT_EQ(lift[1], 0.0);          // 2DOF: the foot follows the floor
  EXPECT_GT(lift[0], 0.5);          // 1DOF: it lifts at times (measured 2.6 s of 5)
  EXPECT_GT(rms[0], 3.0 * rms[1]);  // measured 5.46 vs 1.47 N m
  EXPECT_LT(zmp[1], 0.04);          // 2DOF ZMP inside the sole with margin (half-length 50 mm)
  EXPECT_LT(rg[1], 0.02);           // and it balances
}

// The hip turns the upper link about +y; the foot is on the joint's parent side,
// so a positive w_d must drive the hip backwards (sigma = -1) to raise the
// sole's moment on the ground about +y.
TEST(BalanceController, ServoSignFromTheTree) {
  Pendulum p = makePendulum(TorqueController::TwoDof, false);
  ASSERT_EQ(p.ctrl->signs().size(), 1u);
  EXPECT_EQ(p.ctrl->signs()[0].y(), -1.0);
  EXPECT_EQ(p.ctrl->signs()[0].x(), 0.0);  // no roll joint
}

TEST(BalanceController, CheckpointRestoreIsBitIdenticalAndUpdateDoesNotAllocate) {
  Pendulum p = makePendulum(TorqueController::TwoDof, true, {{0.2, Vec3(0.0, 0.2, 0.0)}});
  resetUpright(*p.world, 0.03);
  sim::World& w = *p.world;
  for (int k = 0; k < 2000; ++k) w.stepOrThrow();
  const sim::SimState cp = w.save();
  EXPECT_FALSE(cp.controller.empty());  // the 2DOF loop's C_B and C_A states
  {
    AllocCounter c;
    for (int k = 0; k < 2000; ++k) w.stepOrThrow();
    EXPECT_EQ(c.stop(), 0);
  }
  const std::uint64_t h1 = w.stateHash();
  const VecX q1 = w.state().q;
  w.restore(cp);
  for (int k = 0; k < 2000; ++k) w.stepOrThrow();
  EXPECT_EQ(w.stateHash(), h1);
  EXPECT_EQ(w.state().q, q1);
}

TEST(BalanceController, BadConfigurationsNameTheProblem) {
  auto msg = [](const BalanceControllerConfig& c, std::unique_ptr<sim::World> w = nullptr) {
    if (!w) w = makeWorld();
    try {
      BalanceController b(w->model(), w->robotInterface(), c);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  BalanceControllerConfig c = config(TorqueController::TwoDof, true);
  c.support = {{"left_sole", "hip", ""}};
  EXPECT_NE(msg(c).find("unknown sole 'left_sole'"), std::string::npos) << msg(c);
  c.support = {{"sole", "knee", ""}};
  EXPECT_NE(msg(c).find("unknown pitch joint 'knee'"), std::string::npos) << msg(c);
  c.support = {{"sole", "", "hip"}};  // the hip turns about y, not the sole's x
  EXPECT_NE(msg(c).find("roll joint 'hip' does not turn sole 'sole' about its x axis"), std::string::npos) << msg(c);
  c.support = {};
  EXPECT_NE(msg(c).find("no support foot"), std::string::npos) << msg(c);
  c.support = {{"sole", "hip", ""}, {"sole", "hip", ""}};
  EXPECT_NE(msg(c).find("listed twice"), std::string::npos) << msg(c);
  // A position-mode hip cannot be driven by the contact-torque loop.
  Model m = robots::loadUrdf(std::string(FULCRUM_SOURCE_DIR) + "/robots/models/paper_pendulum.urdf", true);
  sim::SoleSpec sole;
  sole.name = "sole";
  sole.frame = "sole";
  sim::ActuatorSpec hip;
  hip.joint = "hip";
  hip.mode = sim::ActuatorMode::Position;
  auto w = std::make_unique<sim::World>(std::move(m), std::make_shared<sim::StaticGround>(),
                                        std::vector<sim::SoleSpec>{sole}, std::vector<sim::ActuatorSpec>{hip},
                                        sim::WorldConfig{});
  c.support = {{"sole", "hip", ""}};
  const std::string e = msg(c, std::move(w));
  EXPECT_NE(e.find("pitch joint 'hip' needs a velocity-mode actuator"), std::string::npos) << e;
}

}  // namespace
}  // namespace fulcrum::test
