// Geared servo actuators in the World: identification of the velocity servo
// against the paper's P(s) = 1 / (s (0.004 s + 1)), inertia mismatch, effort
// limit, backdrivability, position and torque modes, and the explicit
// integrators' stability limit of the velocity loop.
//
// The rig: a fixed base and one revolute joint about the vertical axis (gravity
// makes no torque about it) carrying a load link; the joint has armature (the
// reflected rotor inertia of a geared motor). The joint's inertia is then the
// constant M = I_load,zz + armature, and every expected value below follows from
// M q'' = tau_servo + tau_ext in closed form.
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fulcrum/sim/world.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

using sim::ActuatorMode;
using sim::ActuatorSpec;
using sim::World;
using sim::WorldConfig;
using cd = std::complex<double>;

constexpr double kLoadIzz = 0.02;   // [kg m^2] load about the joint axis (CoM on the axis)
constexpr double kArmature = 0.01;  // [kg m^2] reflected rotor inertia
constexpr double kM = kLoadIzz + kArmature;
constexpr double kT = 0.004;        // the paper's servo time constant [s]

Model servoRig(double effort = std::numeric_limits<double>::infinity()) {
  ModelBuilder b("servo_rig");
  b.addRoot("base", Inertia::Zero(), false);
  ModelBuilder::JointSpec j;
  j.name = "joint";
  j.axis = Vec3::UnitZ();
  j.armature = kArmature;
  j.limits.effort = effort;
  b.addLink("base", j, "load", Inertia(1.5, Vec3::Zero(), Vec3(0.03, 0.03, kLoadIzz).asDiagonal()));
  return b.build();
}

// A controller computing each command from the time of the sensor reading.
class FunctionController : public sim::Controller {
 public:
  explicit FunctionController(std::function<double(double)> f, std::function<double(double)> rate = nullptr)
      : f_(std::move(f)), rate_(std::move(rate)) {}
  void update(const sim::SensorReadings& s, sim::Commands& c) override {
    c.value[0] = f_(s.t);
    if (rate_) c.rate[0] = rate_(s.t);
  }

 private:
  std::function<double(double)> f_, rate_;
};

ActuatorSpec servo(ActuatorMode mode, double J = 0.0) {
  ActuatorSpec a;
  a.joint = "joint";
  a.mode = mode;
  a.time_constant = kT;
  a.inertia = J;
  return a;
}

cd P(double w, double T = kT) { return 1.0 / (cd(0, w) * (cd(0, w) * T + 1.0)); }

// ----------------------------------------------------------------------------
// Frequency response of q / w_d.
// ----------------------------------------------------------------------------

struct Identified {
  double f;
  cd H;  // identified q / w_d
};

// Drives w_d = A sin(2 pi f t), waits for the transient (25 time constants of
// the slowest loop), then fits q(t) = a sin + b cos + c by least squares over a
// whole number of periods: H = (a + j b) / A.
Identified identify(double f, const WorldConfig& cfg, double J, double settle) {
  const double A = 1.0, w = 2 * M_PI * f;
  World world(servoRig(), std::make_shared<sim::StaticGround>(), {}, {servo(ActuatorMode::Velocity, J)}, cfg);
  FunctionController ctrl([=](double t) { return A * std::sin(w * t); });
  world.setController(&ctrl);
  world.reset(VecX::Zero(1), VecX::Zero(1));
  const double t0 = settle;
  const int periods = std::max(1, static_cast<int>(std::ceil(0.5 * f)));
  const long n0 = std::lround(t0 / cfg.dt);
  const long n = std::lround(periods / f / cfg.dt);  // samples over whole periods
  for (long i = 0; i < n0; ++i) world.stepOrThrow();
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Vec3 r = Vec3::Zero();
  for (long i = 0; i < n; ++i) {
    world.stepOrThrow();
    const double t = world.state().t;
    const Vec3 phi(std::sin(w * t), std::cos(w * t), 1.0);
    N += phi * phi.transpose();
    r += phi * world.state().q[0];
  }
  const Vec3 x = N.ldlt().solve(r);
  return {f, cd(x[0], x[1]) / A};
}

std::vector<double> logFrequencies(double f0, double f1, int n) {
  std::vector<double> f(n);
  for (int i = 0; i < n; ++i) f[i] = f0 * std::pow(f1 / f0, static_cast<double>(i) / (n - 1));
  return f;
}

struct Errors {
  double gain = 0.0, phase_deg = 0.0;  // worst |gain error| (fraction) and |phase error|
};

Errors compare(const std::vector<Identified>& id, const std::function<cd(double)>& ref, const char* label) {
  Errors e;
  std::printf("%s\n  %8s %12s %12s %10s %10s\n", label, "f [Hz]", "|H|", "|ref|", "gain err", "phase err");
  for (const Identified& r : id) {
    const cd R = ref(2 * M_PI * r.f);
    const double ge = std::abs(r.H) / std::abs(R) - 1.0;
    const double pe = std::arg(r.H / R) * 180.0 / M_PI;
    std::printf("  %8.3f %12.6g %12.6g %9.4f%% %9.4f deg\n", r.f, std::abs(r.H), std::abs(R), 100 * ge, pe);
    e.gain = std::max(e.gain, std::abs(ge));
    e.phase_deg = std::max(e.phase_deg, std::abs(pe));
  }
  std::printf("  worst: gain %.4f %%, phase %.4f deg\n", 100 * e.gain, e.phase_deg);
  return e;
}

// The servo's J equals the joint's inertia (J = 0: armature + M_jj, computed by
// the World): the loop M q'' = (M/T)(w_d - q') is exactly P. With the command
// updated every 0.1 ms step (zero-order hold: a delay of half a step, 0.9 deg at
// 50 Hz) and RK4, the measured response matches P to 2 % in gain and 2 deg.
TEST(SimActuator, ServoIdentificationMatchesP) {
  WorldConfig cfg;
  cfg.dt = 1e-4;
  cfg.control_every = 1;
  cfg.integrator = sim::Integrator::RK4;
  std::vector<Identified> id;
  for (double f : logFrequencies(0.1, 50.0, 12)) id.push_back(identify(f, cfg, 0.0, 25 * kT));
  const Errors e = compare(id, [](double w) { return P(w); }, "servo vs P(s) = 1/(s(0.004 s + 1)), dt 0.1 ms, 10 kHz commands, RK4");
  EXPECT_LT(e.gain, 0.02);
  EXPECT_LT(e.phase_deg, 2.0);
  // The half-step hold delay is the whole phase error: compare with P e^{-j w dt/2}.
  const Errors ez = compare(id, [&](double w) { return P(w) * std::exp(cd(0, -w * cfg.dt / 2)); }, "vs P e^{-jw dt/2}");
  EXPECT_LT(ez.gain, 1e-3);
  EXPECT_LT(ez.phase_deg, 0.05);
}

// At the paper's rates (0.25 ms physics step, 1 kHz controller, semi-implicit
// Euler) the command is held for 1 ms, i.e. delayed by 0.5 ms (9 deg at 50 Hz),
// and the integrator adds its own error. Both are exact in discrete time: with
// a = dt/T, semi-implicit Euler with the servo's damping explicit gives
// v_{n+1} = v_n + a (u_n - v_n), and with it implicit (the default)
// v_{n+1} = v_n + a (u_n - v_{n+1}); then q_{n+1} = q_n + dt v_{n+1}, so
//   explicit: q/u = dt a z / ((z - 1)(z - 1 + a)),
//   implicit: q/u = dt a z / ((z - 1)(z (1 + a) - 1)),
// at z = e^{j w dt}; the fundamental of the command held over 4 steps is
// (1/4) sum_{m<4} e^{-j w m dt} times the sampled sine.
TEST(SimActuator, ServoIdentificationAtPaperRates) {
  for (bool implicit : {false, true}) {
    WorldConfig cfg;  // dt = 0.25 ms, control_every = 4, semi-implicit Euler
    ASSERT_EQ(cfg.integrator, sim::Integrator::SemiImplicitEuler);
    ASSERT_TRUE(cfg.implicit_servo_damping);
    cfg.implicit_servo_damping = implicit;
    SCOPED_TRACE(implicit ? "implicit servo damping" : "explicit servo damping");
    const double dt = cfg.dt;
    const int hold = cfg.control_every;
    std::vector<Identified> id;
    for (double f : logFrequencies(0.1, 50.0, 12)) id.push_back(identify(f, cfg, 0.0, 25 * kT));
    auto discrete = [&](double w) {
      const cd z = std::exp(cd(0, w * dt));
      const double a = dt / kT;
      cd zoh = 0.0;
      for (int m = 0; m < hold; ++m) zoh += std::exp(cd(0, -w * m * dt));
      const cd loop = implicit ? z * (1.0 + a) - 1.0 : z - 1.0 + a;
      return dt * a * z / ((z - 1.0) * loop) * zoh / static_cast<double>(hold);
    };
    const Errors ed = compare(id, discrete, "servo, dt 0.25 ms, 1 kHz commands, Euler vs its exact discrete-time response");
    EXPECT_LT(ed.gain, 1e-3);
    EXPECT_LT(ed.phase_deg, 0.05);
    // Against the continuous P: the gain within 2.5 % over the whole band; the
    // phase within 2 deg (explicit: Euler's lead partly offsets the hold's lag)
    // or 3 deg (implicit: both lag) up to ~16 Hz.
    const Errors e = compare(id, [](double w) { return P(w); }, "the same run vs P(s)");
    EXPECT_LT(e.gain, 0.025);
    std::vector<Identified> low;
    for (const Identified& r : id)
      if (r.f <= 17.0) low.push_back(r);
    const Errors el = compare(low, [](double w) { return P(w); }, "f <= 17 Hz vs P(s)");
    EXPECT_LT(el.gain, 0.02);
    EXPECT_LT(el.phase_deg, implicit ? 3.0 : 2.0);
    EXPECT_GT(e.phase_deg, 4.0);  // and the 1 kHz hold is visible at 50 Hz
  }
}

// When the servo's J differs from the joint's inertia M, the loop is
// M q'' = (J/T)(w_d - q'): q = w_d / (s (T' s + 1)) with T' = T M / J. The
// identification finds T', not the paper's T.
TEST(SimActuator, ServoInertiaMismatchShiftsTheCorner) {
  WorldConfig cfg;
  cfg.dt = 1e-4;
  cfg.control_every = 1;
  cfg.integrator = sim::Integrator::RK4;
  for (double ratio : {0.5, 2.0}) {  // J = ratio * M
    const double J = ratio * kM, Tp = kT * kM / J;
    std::vector<Identified> id;
    for (double f : logFrequencies(0.1, 50.0, 12)) id.push_back(identify(f, cfg, J, 25 * Tp));
    const std::string label = "J = " + std::to_string(ratio) + " M: vs 1/(s(T' s + 1)), T' = " + std::to_string(Tp) + " s";
    const Errors e = compare(id, [&](double w) { return P(w, Tp) * std::exp(cd(0, -w * cfg.dt / 2)); }, label.c_str());
    EXPECT_LT(e.gain, 1e-3);
    EXPECT_LT(e.phase_deg, 0.05);
    const Errors ep = compare(id, [](double w) { return P(w); }, "the same run vs the paper's P");
    EXPECT_GT(ep.phase_deg, 10.0);  // 50 Hz: atan(w T') - atan(w T) = 16.8 / -19.9 deg
  }
}

// ----------------------------------------------------------------------------
// Effort limit, backdrivability, position and torque modes.
// ----------------------------------------------------------------------------

TEST(SimActuator, EffortLimitRespected) {
  // A velocity step far beyond what the limit can deliver: the torque saturates,
  // so q'' = limit / M exactly, until the loop comes out of saturation.
  for (bool from_model : {false, true}) {
    const double limit = 0.5;
    ActuatorSpec a = servo(ActuatorMode::Velocity);
    if (!from_model) a.effort_limit = limit;
    const Model model = from_model ? servoRig(limit) : servoRig();
    World w(model, std::make_shared<sim::StaticGround>(), {}, {a}, WorldConfig{});
    FunctionController ctrl([](double) { return 10.0; });
    w.setController(&ctrl);
    w.reset(VecX::Zero(1), VecX::Zero(1));
    double peak = 0.0;
    long saturated = 0;
    for (int i = 0; i < 4000; ++i) {
      w.stepOrThrow();
      const double tau = w.jointTorques()[0];
      peak = std::max(peak, std::abs(tau));
      if (std::abs(tau) == limit) ++saturated;
      ASSERT_LE(std::abs(tau), limit) << "step " << i;
      if (w.state().t <= 0.1 + 1e-12) {
        // Saturated: v(t) = (limit / M) t (exact for semi-implicit Euler too).
        EXPECT_NEAR(w.state().v[0], limit / kM * w.state().t, 1e-9);
      }
    }
    EXPECT_EQ(peak, limit);
    EXPECT_GT(saturated, 400);
    // Out of saturation once 10 - v < limit T / J: then v -> 10.
    const double t_sat = (10.0 - limit * kT / kM) / (limit / kM);  // ~0.596 s
    EXPECT_LT(t_sat, 1.0);
    EXPECT_NEAR(w.state().v[0], 10.0, 1e-3);
  }
}

// The implicit servo damping applies tau(v) - dt K qdd; with qdd opposing the
// servo (a load torque larger than the limit drags the joint back), applying it
// after the clamp would pass the limit (0.507 N m for a 0.5 N m limit at
// dt = 0.25 ms, 0.545 at 2 ms).
// The applied torque must stay within the limit and reach it exactly.
TEST(SimActuator, ImplicitServoDampingRespectsTheEffortLimit) {
  const double limit = 0.5;
  for (double dt : {1.0e-4, 2.5e-4, 1.0e-3, 2.0e-3}) {
    for (double load : {-0.55, -0.6, -0.8, -2.0}) {
      ActuatorSpec a = servo(ActuatorMode::Velocity);
      a.effort_limit = limit;
      WorldConfig cfg;
      cfg.dt = dt;
      cfg.control_every = 1;
      World w(servoRig(), std::make_shared<sim::StaticGround>(), {}, {a}, cfg);
      FunctionController ctrl([](double) { return 0.0; });  // hold still
      w.setController(&ctrl);
      w.reset(VecX::Zero(1), VecX::Zero(1));
      double peak = 0.0, v_mid = 0.0, t_mid = 0.0;
      const long n = std::lround(0.2 / dt);
      for (long i = 0; i < n; ++i) {
        if (i == n / 2) {
          v_mid = w.state().v[0];
          t_mid = w.state().t;
        }
        w.applyExternalWrench(0, Force(Vec3(0, 0, load), Vec3::Zero()));
        ASSERT_EQ(w.step(), sim::StepStatus::Ok);
        const double tau = w.jointTorques()[0];
        ASSERT_LE(std::abs(tau), limit) << "dt " << dt << ", load " << load << ", step " << i;
        peak = std::max(peak, std::abs(tau));
      }
      EXPECT_EQ(peak, limit) << "dt " << dt << ", load " << load;
      // Saturated in the second half: the servo pushes at the limit against the
      // load, so the joint accelerates at exactly (load + limit) / M.
      const double rate = (load + limit) / kM;
      EXPECT_NEAR((w.state().v[0] - v_mid) / (w.state().t - t_mid), rate, 1e-9 * std::abs(rate))
          << "dt " << dt << ", load " << load;
    }
  }
}

TEST(SimActuator, BackdrivableUnderExternalTorque) {
  // w_d = 0, an external torque about the joint axis: M q'' = tau_ext - (J/T) q',
  // so q' -> tau_ext T / J with time constant T M / J. Not a kinematic ideal.
  const double tau_ext = 0.2;
  for (double J : {0.0, 2.0 * kM}) {
    const double Jeff = J > 0.0 ? J : kM, Tp = kT * kM / Jeff, v_ss = tau_ext * kT / Jeff;
    WorldConfig cfg;
    cfg.dt = 1e-4;
    cfg.integrator = sim::Integrator::RK4;
    World w(servoRig(), std::make_shared<sim::StaticGround>(), {}, {servo(ActuatorMode::Velocity, J)}, cfg);
    FunctionController ctrl([](double) { return 0.0; });
    w.setController(&ctrl);
    w.reset(VecX::Zero(1), VecX::Zero(1));
    double v_at_Tp = 0.0;
    const long n_Tp = std::lround(Tp / cfg.dt);
    for (long i = 0; i < std::lround(0.2 / cfg.dt); ++i) {
      w.applyExternalWrench(0, Force(Vec3(0, 0, tau_ext), Vec3::Zero()));  // pure moment about the axis
      w.stepOrThrow();
      if (i + 1 == n_Tp) v_at_Tp = w.state().v[0];
    }
    SCOPED_TRACE("J = " + std::to_string(Jeff));
    EXPECT_NEAR(w.state().v[0], v_ss, 1e-6 * v_ss);
    EXPECT_NEAR(v_at_Tp, v_ss * (1 - std::exp(-1.0)), 1e-3 * v_ss);
    // The servo pushes back with exactly -(J/T) q' = -tau_ext in steady state.
    EXPECT_NEAR(w.jointTorques()[0], -tau_ext, 1e-6 * tau_ext);
    EXPECT_GT(w.state().q[0], 0.5 * v_ss * 0.2);  // it moved
  }
}

TEST(SimActuator, PositionModeStepResponse) {
  // w_d = k (q_d - q), tau = (M/T)(w_d - q'):  T q'' + q' + k q = k q_d, a
  // second-order, overdamped for 4 k T < 1 (k = 50/s, T = 4 ms: poles at -69.1
  // and -180.9 /s), dominated by the slow pole: "first order" with 1/69 s.
  const double k = 50.0, qd = 0.1;
  const double disc = std::sqrt(1 - 4 * kT * k), s1 = (-1 + disc) / (2 * kT), s2 = (-1 - disc) / (2 * kT);
  auto exact = [&](double t) { return qd * (1 - (s2 * std::exp(s1 * t) - s1 * std::exp(s2 * t)) / (s2 - s1)); };
  for (sim::Integrator integ : {sim::Integrator::SemiImplicitEuler, sim::Integrator::RK4}) {
    WorldConfig cfg;
    cfg.integrator = integ;
    ActuatorSpec a = servo(ActuatorMode::Position);
    a.position_gain = k;
    World w(servoRig(), std::make_shared<sim::StaticGround>(), {}, {a}, cfg);
    FunctionController ctrl([=](double) { return qd; });
    w.setController(&ctrl);
    w.reset(VecX::Zero(1), VecX::Zero(1));
    double worst = 0.0;
    for (int i = 0; i < static_cast<int>(0.3 / cfg.dt); ++i) {
      w.stepOrThrow();
      worst = std::max(worst, std::abs(w.state().q[0] - exact(w.state().t)));
    }
    std::printf("position step (%s): max |q - closed form| = %.3g rad of %.3g\n", sim::integratorName(integ), worst, qd);
    // Euler's error is first order: ~ dt |s2| / 2 ~ 2 % of the fast pole's share.
    EXPECT_LT(worst, (integ == sim::Integrator::RK4 ? 1e-6 : 1e-2) * qd);
    EXPECT_NEAR(w.state().q[0], qd, 1e-6 * qd);  // no steady-state error
  }
}

TEST(SimActuator, PositionModeRampWithRateFeedForward) {
  // q_d = r t with q'_d = r fed forward: w_d = r + k (q_d - q). Starting on the
  // ramp at its speed, the error stays zero; without feed-forward it settles at r / k.
  const double r = 0.3, k = 50.0;
  for (bool ff : {true, false}) {
    WorldConfig cfg;
    cfg.integrator = sim::Integrator::RK4;
    cfg.control_every = 1;
    ActuatorSpec a = servo(ActuatorMode::Position);
    a.position_gain = k;
    World w(servoRig(), std::make_shared<sim::StaticGround>(), {}, {a}, cfg);
    FunctionController ctrl([=](double t) { return r * t; }, [=](double) { return ff ? r : 0.0; });
    w.setController(&ctrl);
    VecX v0(1);
    v0 << r;
    w.reset(VecX::Zero(1), v0);
    for (int i = 0; i < static_cast<int>(0.5 / cfg.dt); ++i) w.stepOrThrow();
    // The command is held over a step: q_d lags the true ramp by up to r dt.
    const double err = r * w.state().t - w.state().q[0];
    if (ff) {
      EXPECT_NEAR(err, 0.0, 2 * r * cfg.dt);
    } else {
      EXPECT_NEAR(err, r / k, 0.02 * r / k);
    }
  }
}

TEST(SimActuator, TorqueModeAppliesTheCommand) {
  const double tau = 0.3;
  WorldConfig cfg;
  cfg.integrator = sim::Integrator::RK4;
  World w(servoRig(), std::make_shared<sim::StaticGround>(), {}, {servo(ActuatorMode::Torque)}, cfg);
  FunctionController ctrl([=](double) { return tau; });
  w.setController(&ctrl);
  w.reset(VecX::Zero(1), VecX::Zero(1));
  for (int i = 0; i < 1000; ++i) {
    w.stepOrThrow();
    ASSERT_EQ(w.jointTorques()[0], tau);  // bit for bit
  }
  // M q'' = tau: RK4 is exact on a constant acceleration.
  const double t = w.state().t;
  EXPECT_NEAR(w.state().q[0], 0.5 * tau / kM * t * t, 1e-12);
  EXPECT_NEAR(w.state().v[0], tau / kM * t, 1e-12);
  // Limited like the other modes.
  ActuatorSpec a = servo(ActuatorMode::Torque);
  a.effort_limit = 0.1;
  World wl(servoRig(), std::make_shared<sim::StaticGround>(), {}, {a}, cfg);
  FunctionController big([](double) { return -5.0; });
  wl.setController(&big);
  wl.reset(VecX::Zero(1), VecX::Zero(1));
  wl.stepOrThrow();
  EXPECT_EQ(wl.jointTorques()[0], -0.1);
  // Passive: nothing.
  World wp(servoRig(), std::make_shared<sim::StaticGround>(), {}, {servo(ActuatorMode::Passive)}, cfg);
  wp.setController(&big);
  wp.reset(VecX::Zero(1), VecX::Zero(1));
  wp.stepOrThrow();
  EXPECT_EQ(wp.jointTorques()[0], 0.0);
}

// ----------------------------------------------------------------------------
// Stability of the velocity loop under explicit integration.
// ----------------------------------------------------------------------------

// The servo gain J/T acts on the joint velocity through the inverse inertia
// (M^-1)_jj of the whole (floating) system, not through 1/J: the loop's rate is
// lambda = (J/T) (M^-1)_jj. For a light link on a floating base (a foot in the
// air, no armature) (M^-1)_jj ~ 1/I_foot >> 1/J and lambda >> 1/T, and the
// explicit integrators are stable only for lambda dt < 2 (semi-implicit Euler)
// or < 2.785 (RK4). Rig: two bodies rotating about a common axis in free space
// (no gravity): a light "foot" (floating root) and a heavy "body" on the joint,
// both with their CoM on the axis, so the dynamics are exactly linear:
//   I_f w_f' = -tau, I_b w_b' = tau, q' = w_b - w_f, tau = (J/T)(w_d - q').
TEST(SimActuator, VelocityLoopExplicitStabilityLimit) {
  const double I_f = 2.9e-4, I_b = 0.2;
  ModelBuilder b("two_body");
  b.setGravity(Vec3::Zero());
  b.addRoot("foot", Inertia(0.3, Vec3::Zero(), Vec3(2e-4, I_f, 2e-4).asDiagonal()), true);
  ModelBuilder::JointSpec j;
  j.name = "joint";
  j.axis = Vec3::UnitY();
  b.addLink("foot", j, "body", Inertia(2.0, Vec3::Zero(), Vec3(0.2, I_b, 0.2).asDiagonal()));
  const Model model = b.build();
  // J = 0: the World takes M_jj = I_b. (M^-1)_jj = 1/I_f + 1/I_b for this rig.
  const double lambda = (I_b / kT) * (1 / I_f + 1 / I_b);
  // Runs the rig for 3000 steps with w_d = 1; returns whether it diverged and the final joint rate.
  auto spin = [&](const WorldConfig& cfg) {
    ActuatorSpec a;
    a.joint = "joint";
    World w(model, std::make_shared<sim::StaticGround>(), {}, {a}, cfg);
    FunctionController ctrl([](double) { return 1.0; });
    w.setController(&ctrl);
    w.reset(model.neutral(), VecX::Zero(model.nv));
    try {
      for (int i = 0; i < 3000; ++i) w.stepOrThrow();
    } catch (const sim::SimulationError&) {
      return std::make_pair(true, w.state().v[6]);
    }
    return std::make_pair(false, w.state().v[6]);
  };
  for (sim::Integrator integ : {sim::Integrator::SemiImplicitEuler, sim::Integrator::RK4}) {
    const double limit = (integ == sim::Integrator::RK4 ? 2.785293563 : 2.0) / lambda;
    for (double factor : {0.9, 1.1}) {
      WorldConfig cfg;
      cfg.dt = factor * limit;
      cfg.control_every = 1;
      cfg.integrator = integ;
      cfg.implicit_servo_damping = false;  // the explicit loop's limit
      const auto [diverged, rate] = spin(cfg);
      SCOPED_TRACE(std::string(sim::integratorName(integ)) + ", dt = " + std::to_string(factor) + " x limit (" +
                   std::to_string(limit * 1e6) + " us)");
      if (factor < 1.0) {
        EXPECT_FALSE(diverged);
        EXPECT_NEAR(rate, 1.0, 1e-6);  // q' -> w_d
      } else {
        EXPECT_TRUE(diverged || std::abs(rate - 1.0) > 1.0);
      }
    }
  }
  // With the servo's damping implicit (the default for Euler), the same rig is
  // stable far beyond the limit, at the paper's dt = 0.25 ms (21.6 x the limit),
  // and the joint rate still converges to w_d.
  for (double dt : {1.1 * 2.0 / lambda, 10.0 * 2.0 / lambda, 2.5e-4}) {
    WorldConfig cfg;
    cfg.dt = dt;
    cfg.control_every = 1;
    const auto [diverged, rate] = spin(cfg);
    EXPECT_FALSE(diverged) << "implicit, dt = " << dt;
    EXPECT_NEAR(rate, 1.0, 1e-6) << "implicit, dt = " << dt;
  }
  // Explicitly, with the paper's dt = 0.25 ms this rig needs (M^-1)_jj < 2 T / (J dt):
  // an armature (reflected rotor inertia) of ~ J dt / (2 T) on the joint.
  std::printf("velocity loop: lambda = %.4g 1/s (1/T = %.4g), Euler limit %.3g us, RK4 limit %.3g us\n", lambda,
              1 / kT, 2e6 / lambda, 2.785293563e6 / lambda);
}

}  // namespace
}  // namespace fulcrum::test
