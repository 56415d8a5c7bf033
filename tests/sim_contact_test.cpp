// Penalty sole contact in the World: static equilibrium, impacts without
// adhesion, Coulomb stick/slip on an incline, a tilting floor, the momentum
// laws along a contact trajectory, the effective rotational stiffness k_e,
// determinism, the divergence guard and allocation-free stepping.
//
// Every expected value is derived in the test from the physics (weight, spring
// laws, Coulomb's law, Newton-Euler, closed-form grid sums), never copied from
// the output of the code under test.
#include <atomic>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Eigenvalues>

#include "fulcrum/sim/world.h"
#include "alloc_counter.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

using sim::FootContact;
using sim::World;
using sim::WorldConfig;

constexpr double g0 = 9.81;

// A solid box of mass m and edges a (x), b (y), c (z): rotational inertia about its centre.
Mat3 boxInertia(double m, double a, double b, double c) {
  return Vec3(m * (b * b + c * c) / 12.0, m * (a * a + c * c) / 12.0, m * (a * a + b * b) / 12.0).asDiagonal();
}

// A floating box 0.10 x 0.05 x 0.02 m of mass m. The link frame is at the centre
// of its bottom face ("sole" frame, identity placement); the centre of mass is at
// (cx, cy, 0.01) in that frame (an off-centre CoM models an uneven load). A frame
// "ft" 0.015 m above the sole plays the ankle F/T sensor.
struct BoxSpec {
  double m = 2.0;
  double cx = 0.0, cy = 0.0, h = 0.01;
};
constexpr double kBoxL = 0.10, kBoxW = 0.05, kBoxH = 0.02;

Model floatingBox(const BoxSpec& s) {
  ModelBuilder b("box");
  b.addRoot("box", Inertia(s.m, Vec3(s.cx, s.cy, s.h), boxInertia(s.m, kBoxL, kBoxW, kBoxH)), true);
  b.addFrame("sole", "box", Transform::Identity());
  b.addFrame("ft", "box", Transform(Mat3::Identity(), Vec3(0.0, 0.0, 0.015)));
  return b.build();
}

sim::SoleSpec boxSole(int nx, int ny, const sim::ContactParams& p = {}) {
  sim::SoleSpec s;
  s.name = "sole";
  s.frame = "sole";
  s.length = kBoxL;
  s.width = kBoxW;
  s.nx = nx;
  s.ny = ny;
  s.params = p;
  return s;
}

// q for a floating body at position p with rotation R (wxyz quaternion).
VecX floatingQ(const Vec3& p, const Mat3& R) {
  VecX q(7);
  const Quat Q(R);
  q << p.x(), p.y(), p.z(), Q.w(), Q.x(), Q.y(), Q.z();
  return q;
}

Mat3 baseRotation(const VecX& q) { return Quat(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix(); }

// Contact point positions of a sole grid in the sole frame (independent of the engine's layout code).
std::vector<Vec3> gridPoints(int nx, int ny, double L, double W) {
  std::vector<Vec3> pts;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) pts.emplace_back(L * (double(ix) / (nx - 1) - 0.5), W * (double(iy) / (ny - 1) - 0.5), 0.0);
  return pts;
}

// sum_{a=0}^{n-1} (a/(n-1) - 1/2)^2 = n (n+1) / (12 (n-1)).
double gridSecondMoment(int n) { return n * (n + 1.0) / (12.0 * (n - 1.0)); }

// A controller that holds constant commands.
class ConstantCommands : public sim::Controller {
 public:
  explicit ConstantCommands(std::vector<double> v) : v_(std::move(v)) {}
  void update(const sim::SensorReadings&, sim::Commands& c) override {
    for (size_t i = 0; i < v_.size(); ++i) c.value[i] = v_[i];
  }
  std::vector<double> v_;
};

// ----------------------------------------------------------------------------
// Static equilibrium: weight carried, penetration m g / (N k), ZMP under the CoM.
// ----------------------------------------------------------------------------

struct EquilibriumCase {
  BoxSpec box;
  int nx, ny;
};

void checkEquilibrium(const EquilibriumCase& c) {
  const Model model = floatingBox(c.box);
  const sim::SoleSpec sole = boxSole(c.nx, c.ny);
  const int N = c.nx * c.ny;
  const double k = sole.params.stiffness;
  const double W = c.box.m * g0;
  const double d0 = W / (N * k);  // every point sinks the same for a centred load
  World w(model, std::make_shared<sim::StaticGround>(), {sole}, {}, WorldConfig{}, {"ft"});
  w.reset(floatingQ(Vec3(0, 0, -d0), Mat3::Identity()), VecX::Zero(6));
  const int steps = static_cast<int>(1.5 / w.config().dt);  // slowest contact mode decays in ~10 ms
  for (int i = 0; i < steps; ++i) w.stepOrThrow();
  // One more step so the sensors (read every control_every steps) are of the last state.
  while (w.state().step % w.config().control_every != 0) w.stepOrThrow();
  w.stepOrThrow();

  const VecX& q = w.state().q;
  const Mat3 R = baseRotation(q);
  const Vec3 p = q.head<3>();
  const Vec3 com = p + R * Vec3(c.box.cx, c.box.cy, c.box.h);
  const sim::SoleWrench& sw = w.soleWrenches()[0];
  const sim::ForceTorqueReading& ft = w.sensors().ft[0];
  SCOPED_TRACE("grid " + std::to_string(c.nx) + "x" + std::to_string(c.ny) + ", CoM (" + std::to_string(c.box.cx) +
               ", " + std::to_string(c.box.cy) + ")");

  // Weight carried, to 1e-6 of the weight.
  EXPECT_NEAR(sw.force_world.z(), W, 1e-6 * W);
  EXPECT_NEAR(sw.normal_force, W, 1e-6 * W);
  // The F/T sensor tilts with the foot: its normal component is W cos(tilt).
  const double cos_tilt = R(2, 2);
  EXPECT_NEAR(ft.normal_force, W * cos_tilt, 1e-6 * W);
  EXPECT_NEAR(sw.force_world.head<2>().norm(), 0.0, 1e-6 * W);
  EXPECT_EQ(sw.status, FootContact::Touching);
  EXPECT_EQ(sw.points_in_contact, N);
  // The sensor measures the foot pushing down: -W along its z axis.
  EXPECT_NEAR(ft.wrench_sensor.lin().z(), -W * cos_tilt, 1e-6 * W);

  // Penetration: sum_i k d_i = W, so the mean depth is W / (N k) for any CoM.
  double mean_depth = 0.0;
  for (const Vec3& s : gridPoints(c.nx, c.ny, kBoxL, kBoxW)) mean_depth += -(p + R * s).z() / N;
  EXPECT_NEAR(mean_depth, d0, 1e-6 * d0);
  if (c.box.cx == 0.0 && c.box.cy == 0.0) {
    EXPECT_NEAR(-p.z(), d0, 1e-6 * d0);
  }

  // ZMP (from the F/T reading, sensor 15 mm above the sole) at the CoM's ground projection.
  ASSERT_TRUE(ft.valid_zmp);
  EXPECT_NEAR(ft.zmp_world.x(), com.x(), 1e-7);
  EXPECT_NEAR(ft.zmp_world.y(), com.y(), 1e-7);
  // Same point in the sole frame: where the vertical through the CoM pierces the
  // (tilted) sole plane, c - (c_z / u_z) u with u the world vertical in sole axes.
  const Vec3 cb(c.box.cx, c.box.cy, c.box.h), u = R.transpose() * Vec3::UnitZ();
  const Vec3 pierce = cb - (cb.z() / u.z()) * u;
  EXPECT_NEAR(ft.zmp_sole.x(), pierce.x(), 1e-7);
  EXPECT_NEAR(ft.zmp_sole.y(), pierce.y(), 1e-7);
  // The centre of the normal forces alone: the stuck anchors keep a small
  // self-equilibrated tangential pre-stress from the settling, whose moment on
  // the tilted sole moves it by up to 1.9e-7 m (3 x 3, 5 kg) from the ZMP above.
  EXPECT_NEAR(sw.cop_world.x(), com.x(), 5e-7);
  EXPECT_NEAR(sw.cop_world.y(), com.y(), 5e-7);

  std::printf("equilibrium %dx%d, CoM (%.3f, %.3f), %.0f kg: |F_n - W|/W = %.2e, mean depth %.6g m (W/(N k) = %.6g), "
              "|ZMP - CoM projection| = %.2e m, tilt (%.4g, %.4g) mrad\n",
              c.nx, c.ny, c.box.cx, c.box.cy, c.box.m, std::abs(sw.normal_force - W) / W, mean_depth, d0,
              (ft.zmp_world - com).head<2>().norm(), 1e3 * R(2, 1), 1e3 * R(0, 2));
  // Tilt from the moment balance about the sole centre, linearised:
  //   k_e,pitch theta_y = W (cx + h theta_y)  =>  theta_y = W cx / (k_e,pitch - W h)
  //   k_e,roll  theta_x = W (-cy + h theta_x) =>  theta_x = -W cy / (k_e,roll - W h)
  const double ke_pitch = k * c.ny * kBoxL * kBoxL * gridSecondMoment(c.nx);
  const double ke_roll = k * c.nx * kBoxW * kBoxW * gridSecondMoment(c.ny);
  const double th_y = W * c.box.cx / (ke_pitch - W * c.box.h);
  const double th_x = -W * c.box.cy / (ke_roll - W * c.box.h);
  // Small-angle rotation: R ~ I + [theta]x, so theta_y = R(0,2), theta_x = R(2,1).
  EXPECT_NEAR(R(0, 2), th_y, 0.01 * std::abs(th_y) + 1e-9);
  EXPECT_NEAR(R(2, 1), th_x, 0.01 * std::abs(th_x) + 1e-9);
}

TEST(SimContact, EquilibriumCentredCoM) {
  for (auto [nx, ny] : {std::pair{2, 2}, std::pair{3, 3}, std::pair{5, 3}}) checkEquilibrium({BoxSpec{}, nx, ny});
}

TEST(SimContact, EquilibriumOffCentreCoM) {
  // Offsets small enough that every point stays loaded (checked by points_in_contact).
  BoxSpec b;
  b.cx = 0.015;
  b.cy = -0.004;
  checkEquilibrium({b, 2, 2});
  checkEquilibrium({b, 3, 3});
  b.m = 5.0;
  b.cx = -0.02;
  b.cy = 0.006;
  checkEquilibrium({b, 3, 3});
}

// ----------------------------------------------------------------------------
// Drop: no adhesion, decreasing bounces, energy lost in the dampers.
// ----------------------------------------------------------------------------

void checkDrop(sim::Integrator integrator) {
  SCOPED_TRACE(sim::integratorName(integrator));
  BoxSpec bs;
  const Model model = floatingBox(bs);
  sim::ContactParams cp;
  cp.damping = 20.0;  // zeta = N c / (2 sqrt(N k m)) = 0.1: a lively bounce
  const sim::SoleSpec sole = boxSole(3, 3, cp);
  WorldConfig cfg;
  cfg.integrator = integrator;
  World w(model, std::make_shared<sim::StaticGround>(), {sole}, {}, cfg);
  // Dropped from 5 cm, slightly rolled so the points land at different times.
  const Mat3 R0 = Eigen::AngleAxisd(0.01, Vec3::UnitX()).toRotationMatrix();
  w.reset(floatingQ(Vec3(0, 0, 0.05), R0), VecX::Zero(6));
  Data d(model);
  const std::vector<Vec3> pts = gridPoints(3, 3, kBoxL, kBoxW);
  auto energy = [&](const VecX& q, const VecX& v) { return kineticEnergy(model, d, q, v) + potentialEnergy(model, d, q); };

  // Phases: flight (no point in contact) and contact. Per flight phase: the
  // energy at its first and last step, the number of steps, the CoM apex.
  struct Flight {
    double e_first = 0.0, e_last = 0.0, apex = -1e300;
    long n = 0;
  };
  std::vector<Flight> flights(1);
  flights[0].e_first = energy(w.state().q, w.state().v);
  bool in_flight = true;
  long pulling_cases = 0;   // points inside the ground whose spring-damper would pull
  double worst_sum = 0.0;   // |engine normal force - sum of clamped point forces|
  const double dt = cfg.dt;
  const int steps = static_cast<int>(1.5 / dt);
  for (int i = 0; i < steps; ++i) {
    w.stepOrThrow();
    // data() and soleWrenches() come from the same (last) evaluation of the step.
    const Data& dw = w.data();
    const sim::SoleWrench& sw = w.soleWrenches()[0];
    const Transform X = dw.oMi[0];
    const Motion V = dw.v[0];
    double sum = 0.0;
    bool any = false;
    for (const Vec3& s : pts) {
      const Vec3 pw = X.actPoint(s);
      const double depth = -pw.z();
      if (depth <= 0.0) continue;
      // V is about data.origin, the box's own origin (body 0): the lever is R s.
      const double vz = (V.lin() + V.ang().cross(Vec3(X.R * s))).z();
      const double raw = cp.stiffness * depth - cp.damping * vz;
      if (raw < 0.0) ++pulling_cases;
      if (raw > 0.0) {
        sum += raw;
        any = true;
      }
    }
    worst_sum = std::max(worst_sum, std::abs(sw.normal_force - sum) / (1.0 + sum));
    ASSERT_GE(sw.normal_force, 0.0) << "step " << i;
    ASSERT_GE(sw.force_world.z(), 0.0) << "step " << i;
    ASSERT_GE(w.sensors().ft[0].normal_force, 0.0) << "step " << i;
    ASSERT_LE(w.sensors().ft[0].wrench_sensor.lin().z(), 0.0) << "step " << i;  // the foot only pushes
    const bool flight = !any && w.soleWrenches()[0].points_in_contact == 0;
    const double e = energy(w.state().q, w.state().v);
    if (flight && !in_flight) {
      flights.emplace_back();
      flights.back().e_first = e;
    }
    in_flight = flight;
    if (flight) {
      const VecX& q = w.state().q;
      Flight& f = flights.back();
      f.e_last = e;
      ++f.n;
      f.apex = std::max(f.apex, (q.head<3>() + baseRotation(q) * Vec3(bs.cx, bs.cy, bs.h)).z());
    }
  }
  EXPECT_LT(worst_sum, 1e-9) << "engine normal force differs from the sum of non-pulling point forces";
  EXPECT_GT(pulling_cases, 0) << "the drop never exercised the no-adhesion clamp";
  ASSERT_GE(flights.size(), 4u) << "expected at least three bounces";
  // In flight the energy is conserved, up to the integrator: RK4 is exact for
  // free fall; semi-implicit Euler loses exactly m g^2 dt^2 / 2 per step of free
  // fall (v' = v - g dt, z' = z + v' dt); once the box tumbles, its body-frame
  // velocity (v_B' = v_B + dt (R^T g - w x v_B)) adds O(dt^2 |w x v_B|^2) per
  // step: below 5e-5 J per flight here (the drop energy is m g 0.05 m ~ 1 J).
  const double euler_loss = 0.5 * bs.m * g0 * g0 * dt * dt;
  const double tol = integrator == sim::Integrator::SemiImplicitEuler ? 5e-5 : 1e-12;
  for (size_t k = 0; k + 1 < flights.size(); ++k) {
    const Flight& f = flights[k];
    if (f.n < 10) continue;
    // Flight 0 starts at the initial state (n free steps), later ones one step in (n - 1).
    const long free_steps = k == 0 ? f.n : f.n - 1;
    const double predicted = integrator == sim::Integrator::SemiImplicitEuler ? -euler_loss * free_steps : 0.0;
    std::printf("flight %zu: %ld steps, dE %.6g J (predicted %.6g), apex %.6g m\n", k, f.n, f.e_last - f.e_first,
                predicted, f.apex);
    EXPECT_NEAR(f.e_last - f.e_first, predicted, tol) << "flight " << k;
    if (k > 0) {
      // Each impact loses energy, each bounce is lower.
      EXPECT_LT(f.e_first, flights[k - 1].e_last) << "impact " << k << " did not lose energy";
      EXPECT_LT(f.apex, flights[k - 1].apex) << "bounce " << k << " is not lower";
    }
  }
  // The first impact from 5 cm: restitution of a linear spring-damper with
  // zeta = 0.1 is e = exp(-zeta pi / sqrt(1 - zeta^2)) ~ 0.73 (ignoring gravity
  // during the impact and the no-pull clamp, which only removes energy), so the
  // energy above rest drops to at most ~e^2 ~ 0.53 of the drop energy.
  const double rest = potentialEnergy(model, d, floatingQ(Vec3::Zero(), Mat3::Identity()));
  const double e0 = flights[0].e_last - rest, e1 = flights[1].e_first - rest;
  const double zeta = 0.1, e_rest = std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta));
  std::printf("first impact: energy ratio %.4f (linear spring-damper bound e^2 = %.4f)\n", e1 / e0, e_rest * e_rest);
  EXPECT_LT(e1 / e0, e_rest * e_rest * 1.05);
  EXPECT_GT(e1 / e0, 0.2);
}

TEST(SimContact, DropNeverSticksAndLosesEnergy) {
  checkDrop(sim::Integrator::SemiImplicitEuler);
  checkDrop(sim::Integrator::RK4);
}

// ----------------------------------------------------------------------------
// Coulomb friction on a static incline.
// ----------------------------------------------------------------------------

struct InclineResult {
  std::vector<double> t, s;  // time, displacement along the slope (downhill +)
  FootContact status_end;
  double s_end, sdot_end;
};

// The ground is the world z = 0 plane rotated by theta about y: downhill is +x_G.
InclineResult runIncline(double theta, double mu, double seconds) {
  BoxSpec bs;
  const Model model = floatingBox(bs);
  sim::ContactParams cp;
  cp.friction = mu;
  const sim::SoleSpec sole = boxSole(2, 2, cp);
  const Mat3 RG = Eigen::AngleAxisd(theta, Vec3::UnitY()).toRotationMatrix();
  const Transform XG(RG, Vec3::Zero());
  World w(model, std::make_shared<sim::StaticGround>(XG), {sole}, {}, WorldConfig{});
  // At rest, at the normal equilibrium depth m g cos(theta) / (N k), sole on the slope.
  const double d0 = bs.m * g0 * std::cos(theta) / (4 * cp.stiffness);
  w.reset(floatingQ(XG.actPoint(Vec3(0, 0, -d0)), RG), VecX::Zero(6));
  InclineResult r;
  const int steps = static_cast<int>(seconds / w.config().dt);
  for (int i = 0; i < steps; ++i) {
    w.stepOrThrow();
    const Vec3 pG = XG.actInvPoint(w.state().q.head<3>());
    r.t.push_back(w.state().t);
    r.s.push_back(pG.x());
  }
  r.status_end = w.soleWrenches()[0].status;
  r.s_end = r.s.back();
  // v_B is in body axes = ground axes here (the box stays aligned with the slope).
  r.sdot_end = (RG.transpose() * baseRotation(w.state().q) * w.state().v.segment<3>(3)).x();
  return r;
}

TEST(SimContact, InclineSticksBelowFrictionAngle) {
  const double mu = 0.5, phi = std::atan(mu);  // 26.57 deg
  for (double theta : {0.5 * phi, phi - 3.0 * M_PI / 180.0}) {
    SCOPED_TRACE("theta = " + std::to_string(theta * 180 / M_PI) + " deg");
    const InclineResult r = runIncline(theta, mu, 1.0);
    // Stuck: only the tangential springs' deflection, m g sin(theta) / (N k_t).
    const double defl = 2.0 * g0 * std::sin(theta) / (4 * 2.0e4);
    std::printf("incline %.2f deg, mu %.2f (atan mu = %.2f deg): displacement after 1 s %.4g m (m g sin / (N k_t) = %.4g m)\n",
                theta * 180 / M_PI, mu, phi * 180 / M_PI, r.s_end, defl);
    EXPECT_NEAR(r.s_end, defl, 0.05 * defl);
    EXPECT_LT(std::abs(r.s_end), 2e-4);
    EXPECT_LT(std::abs(r.sdot_end), 1e-6);
    EXPECT_EQ(r.status_end, FootContact::Touching);
  }
}

TEST(SimContact, InclineSlidesAboveFrictionAngle) {
  const double mu = 0.5, phi = std::atan(mu);
  for (double theta : {phi + 3.0 * M_PI / 180.0, phi + 10.0 * M_PI / 180.0}) {
    SCOPED_TRACE("theta = " + std::to_string(theta * 180 / M_PI) + " deg");
    const InclineResult r = runIncline(theta, mu, 1.0);
    // Least-squares fit s = s0 + v0 t + a t^2 / 2 over t in [0.2, 1] s.
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Vec3 b = Vec3::Zero();
    for (size_t i = 0; i < r.t.size(); ++i) {
      if (r.t[i] < 0.2) continue;
      const Vec3 phi_i(1.0, r.t[i], 0.5 * r.t[i] * r.t[i]);
      A += phi_i * phi_i.transpose();
      b += phi_i * r.s[i];
    }
    const Vec3 x = A.ldlt().solve(b);
    const double a_expected = g0 * (std::sin(theta) - mu * std::cos(theta));
    std::printf("incline %.2f deg, mu %.2f: fitted acceleration %.6g m/s^2 (g (sin - mu cos) = %.6g), error %.3g %%\n",
                theta * 180 / M_PI, mu, x[2], a_expected, 100 * (x[2] / a_expected - 1));
    EXPECT_NEAR(x[2], a_expected, 0.005 * a_expected);
    EXPECT_EQ(r.status_end, FootContact::Sliding);
    EXPECT_GT(r.sdot_end, 0.0);
  }
}

// The friction element never adds energy.
// ----------------------------------------------------------------------------

// Mechanical energy of the box on a static incline: kinetic + gravity + the
// normal springs (k d^2 / 2 for the points below the ground) + the anchor springs
// (k_t |p_t - a|^2 / 2 for the points in contact, with the stored anchors).
double inclineEnergy(const World& w, const Model& model, Data& d, const Transform& XG, const sim::SoleSpec& sole) {
  const VecX& q = w.state().q;
  const VecX& v = w.state().v;
  double e = kineticEnergy(model, d, q, v) + potentialEnergy(model, d, q);
  const Mat3 R = baseRotation(q);
  const auto pts = gridPoints(sole.nx, sole.ny, sole.length, sole.width);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec3 pG = XG.actInvPoint(q.head<3>() + R * pts[i]);
    const sim::ContactPointState& st = w.state().contact[i];
    if (pG.z() < 0.0) e += 0.5 * sole.params.stiffness * pG.z() * pG.z();
    if (pG.z() < 0.0 && st.status != sim::PointContact::Lifted)
      e += 0.5 * sole.params.tangential_stiffness * (pG.head<2>() - st.anchor.head<2>()).squaredNorm();
  }
  return e;
}

struct EnergyRun {
  double worst_rise = 0.0;       // largest E(n+1) - E(n) over the run [J]
  double worst_slip_rise = -1e300;  // the same over the steps with a stick -> slip transition
  int transitions = 0;           // steps on which some point went from Touching to Sliding
  double s_end = 0.0;            // displacement along the slope [m]
};

EnergyRun runInclineEnergy(double theta_deg, double seconds) {
  BoxSpec bs;
  const Model model = floatingBox(bs);
  Data d(model);
  sim::ContactParams cp;
  cp.friction = 0.5;
  const sim::SoleSpec sole = boxSole(2, 2, cp);
  const double theta = theta_deg * M_PI / 180.0;
  const Mat3 RG = Eigen::AngleAxisd(theta, Vec3::UnitY()).toRotationMatrix();
  const Transform XG(RG, Vec3::Zero());
  World w(model, std::make_shared<sim::StaticGround>(XG), {sole}, {}, WorldConfig{});
  const double d0 = bs.m * g0 * std::cos(theta) / (4 * cp.stiffness);
  w.reset(floatingQ(XG.actPoint(Vec3(0, 0, -d0)), RG), VecX::Zero(6));
  EnergyRun r;
  double e = inclineEnergy(w, model, d, XG, sole);
  std::vector<sim::PointContact> before(4);
  const int steps = static_cast<int>(seconds / w.config().dt);
  for (int i = 0; i < steps; ++i) {
    for (int k = 0; k < 4; ++k) before[k] = w.state().contact[k].status;
    w.stepOrThrow();
    const double e1 = inclineEnergy(w, model, d, XG, sole);
    bool slip = false;
    for (int k = 0; k < 4; ++k)
      slip = slip || (before[k] == sim::PointContact::Touching && w.state().contact[k].status == sim::PointContact::Sliding);
    r.worst_rise = std::max(r.worst_rise, e1 - e);
    if (slip) {
      ++r.transitions;
      r.worst_slip_rise = std::max(r.worst_slip_rise, e1 - e);
    }
    e = e1;
  }
  r.s_end = XG.actInvPoint(w.state().q.head<3>()).x();
  return r;
}

// At 23.6 deg (below atan 0.5 = 26.57 deg) the slab sticks and ends at the
// anchor springs' own static deflection m g sin(theta) / (N k_t): the element
// moved its anchors against the slip before (6.6 % short in the run,
// 1.06 % here, with an energy rise of 1.85e-4 J in one step).
TEST(SimContact, FrictionElementEndsAtTheStaticDeflection) {
  const EnergyRun r = runInclineEnergy(23.6, 1.0);
  const double defl = 2.0 * g0 * std::sin(23.6 * M_PI / 180.0) / (4 * 2.0e4);
  std::printf("23.6 deg: displacement %.6g m, m g sin / (N k_t) = %.6g m (%.3g %%), largest energy rise per step %.3g J\n",
              r.s_end, defl, 100 * (r.s_end / defl - 1), r.worst_rise);
  EXPECT_NEAR(r.s_end, defl, 1e-3 * defl);
}

// A stick -> slip transition (a slab released at rest on 29.6 deg, above the
// friction angle: its anchors load up, then slip): the mechanical energy never
// rises across a step, at the transitions or elsewhere.
TEST(SimContact, FrictionElementNeverAddsEnergy) {
  for (double deg : {23.6, 29.6, 36.6}) {
    SCOPED_TRACE("theta = " + std::to_string(deg) + " deg");
    const EnergyRun r = runInclineEnergy(deg, 0.5);
    std::printf("%.1f deg: %d stick -> slip steps, largest energy rise over them %.3g J, over the run %.3g J\n", deg,
                r.transitions, r.worst_slip_rise, r.worst_rise);
    if (deg > 26.57) EXPECT_GT(r.transitions, 0);
    EXPECT_LE(r.worst_slip_rise, 1e-12);
    EXPECT_LE(r.worst_rise, 1e-12);
  }
}

// ----------------------------------------------------------------------------
// Tilting floor (the paper's +-15 deg at 1 Hz): the resting foot follows it.
// ----------------------------------------------------------------------------

TEST(SimContact, TiltingFloorFollowedContinuousWrench) {
  BoxSpec bs;
  const Model model = floatingBox(bs);
  const sim::SoleSpec sole = boxSole(3, 3);  // mu = 0.8 > tan 15 deg
  const double A = 15.0 * M_PI / 180.0, f = 1.0, wf = 2 * M_PI * f;
  // Phase pi/2: the floor starts at +15 deg and at rest, so the box can start at rest on it.
  auto ground = std::make_shared<sim::TiltingGround>(Vec3::UnitY(), Vec3::Zero(), A, f, M_PI / 2);
  World w(model, ground, {sole}, {}, WorldConfig{}, {"ft"});
  Transform XG;
  Motion vG;
  ground->evaluate(0.0, XG, vG);
  const Vec3 r0(0.1, 0.0, 0.0);  // box 10 cm from the pivot, along the floor
  const double d0 = bs.m * g0 * std::cos(A) / (9 * 2.0e4);
  w.reset(floatingQ(XG.actPoint(r0 + Vec3(0, 0, -d0)), XG.R), VecX::Zero(6));

  double worst_angle = 0.0, worst_drift = 0.0, worst_force_err = 0.0;
  double worst_jump_w = 0.0, worst_jump_s = 0.0, max_w = 0.0, max_s = 0.0;
  Vec6 prev_w = Vec6::Zero(), prev_s = Vec6::Zero();
  const int every = w.config().control_every;
  const double dt = w.config().dt;
  const int steps = static_cast<int>(3.0 / dt);
  const Vec3 c_body(bs.cx, bs.cy, bs.h);
  for (int i = 0; i < steps; ++i) {
    const double t = w.state().t;
    const Vec3 com_t = w.state().q.head<3>() + baseRotation(w.state().q) * c_body;
    w.stepOrThrow();
    const sim::SoleWrench& sw = w.soleWrenches()[0];  // Euler: of the state at t
    ASSERT_EQ(sw.points_in_contact, 9) << "the foot lost contact at t = " << t;
    ASSERT_EQ(sw.status, FootContact::Touching) << "the foot slipped at t = " << t;
    // Continuity: step-to-step change of the world wrench, and of the F/T reading
    // between consecutive control ticks.
    const Vec6 Wn = sw.wrench_world.m;
    const Vec6 S = w.sensors().ft[0].wrench_sensor.m;
    // (from 0.1 s on: the start, at rest on an accelerating floor, is not an equilibrium)
    if (t > 0.1) worst_jump_w = std::max(worst_jump_w, (Wn - prev_w).cwiseAbs().maxCoeff());
    if (i % every == 0) {
      if (t > 0.1) worst_jump_s = std::max(worst_jump_s, (S - prev_s).cwiseAbs().maxCoeff());
      prev_s = S;
    }
    prev_w = Wn;
    max_w = std::max(max_w, Wn.cwiseAbs().maxCoeff());
    max_s = std::max(max_s, S.cwiseAbs().maxCoeff());
    if (t < 1.0) continue;  // let the start-up transient die
    // The box moves with the floor: orientation and position in the ground frame.
    const double t1 = w.state().t;
    Transform Xg;
    Motion vg;
    ground->evaluate(t1, Xg, vg);
    const VecX& q = w.state().q;
    const Mat3 Rrel = Xg.R.transpose() * baseRotation(q);
    worst_angle = std::max(worst_angle, Eigen::AngleAxisd(Rrel).angle());
    worst_drift = std::max(worst_drift, (Xg.actInvPoint(q.head<3>()) - (r0 + Vec3(0, 0, -d0))).norm());
    // Newton: the contact force is m (a_G - g), with a_G the acceleration of a point
    // carried by the floor rotating about the pivot: alpha x r + omega x (omega x r).
    const double thd = -A * wf * std::sin(wf * t), thdd = -A * wf * wf * std::cos(wf * t);
    const Vec3 om = Vec3::UnitY() * thd, al = Vec3::UnitY() * thdd;
    const Vec3 aG = al.cross(com_t) + om.cross(om.cross(com_t));
    const Vec3 F_expected = bs.m * (aG - model.gravity);
    worst_force_err = std::max(worst_force_err, (sw.force_world - F_expected).norm());
  }
  const double Wt = bs.m * g0;
  EXPECT_LT(worst_angle, 0.1 * M_PI / 180.0) << "the box does not follow the floor's tilt";
  EXPECT_LT(worst_drift, 1e-4) << "the box creeps on the floor";
  EXPECT_LT(worst_force_err, 1e-3 * Wt) << "contact force differs from m (a_G - g)";
  // Continuity: per physics step < 1e-3 of the largest entry, per control tick (4 steps) < 5e-3.
  EXPECT_LT(worst_jump_w, 1e-3 * max_w);
  EXPECT_LT(worst_jump_s, 5e-3 * max_s);
  std::printf("tilting floor: angle %.3g rad, drift %.3g m, |F - m(a-g)| %.3g N (W = %.3g N), "
              "max step jump %.3g of %.3g (world), %.3g of %.3g (F/T)\n",
              worst_angle, worst_drift, worst_force_err, Wt, worst_jump_w, max_w, worst_jump_s, max_s);
}

// ----------------------------------------------------------------------------
// Momentum laws along a contact trajectory (RK4, small dt).
// ----------------------------------------------------------------------------

// The box with an off-centre CoM, carried by the tilting floor 11 cm from the
// pivot: the contact force varies in magnitude and direction, the angular
// momentum about a fixed point swings with the floor, and (after 0.1 s) every
// point is in contact and sticks, so the trajectory is smooth and central
// differences of the momenta are second-order accurate.
TEST(SimContact, MomentumLawsAlongContactTrajectory) {
  BoxSpec bs;
  bs.cx = 0.01;
  bs.cy = -0.005;
  const Model model = floatingBox(bs);
  const sim::SoleSpec sole = boxSole(3, 3);
  const double A = 15.0 * M_PI / 180.0;
  auto ground = std::make_shared<sim::TiltingGround>(Vec3::UnitY(), Vec3::Zero(), A, 1.0, M_PI / 2);
  WorldConfig cfg;
  cfg.integrator = sim::Integrator::RK4;
  cfg.dt = 1e-4;
  World w(model, ground, {sole}, {}, cfg);
  Transform XG;
  Motion vG;
  ground->evaluate(0.0, XG, vG);
  const double d0 = bs.m * g0 * std::cos(A) / (9 * 2.0e4);
  VecX v0 = VecX::Zero(6);
  v0.head<3>() = Vec3(0.05, -0.08, 0.05);  // body-frame angular velocity: the box rocks
  w.reset(floatingQ(XG.actPoint(Vec3(0.1, 0.05, -d0)), XG.R), v0);

  const Vec3 P(0.3, -0.2, 0.1);  // a fixed world point
  Data d(model);
  std::vector<Force> fext(model.nb);
  std::vector<sim::SoleWrench> out(1);
  const int n = static_cast<int>(0.8 / cfg.dt);
  std::vector<Vec3> p(n), L(n), dp_expected(n), dL_expected(n);
  for (int k = 0; k < n; ++k) {
    const sim::SimState& st = w.state();
    forwardKinematics(model, d, st.q, st.v);  // in-pass centroidal quantities
    p[k] = d.hg.lin();
    L[k] = angularMomentumAbout(d, P);
    std::vector<sim::ContactPointState> pts = st.contact;  // the anchors the next step starts from
    w.contact().compute(model, d, *ground, st.t, pts, false, fext, out);
    // After the start-up transient (the box starts at rest on the accelerating
    // floor and briefly slips), every point is in contact and sticks.
    if (st.t > 0.1) {
      ASSERT_EQ(out[0].status, FootContact::Touching) << "t = " << st.t;
    }
    const Vec3 F = out[0].force_world;
    const Vec3 n_O = out[0].wrench_world.ang();  // contact torque about the world origin
    dp_expected[k] = d.mass * model.gravity + F;
    // Eq. (11) of the paper about P: dL_P/dt = M (r_G - P) x g + sum (n_O - P x f).
    dL_expected[k] = d.mass * (d.com - P).cross(model.gravity) + (n_O - P.cross(F));
    w.stepOrThrow();
  }
  double err_p = 0.0, err_L = 0.0, max_dp = 0.0, max_dL = 0.0;
  for (int k = static_cast<int>(0.1 / cfg.dt) + 1; k + 1 < n; ++k) {
    const Vec3 dp = (p[k + 1] - p[k - 1]) / (2 * cfg.dt), dL = (L[k + 1] - L[k - 1]) / (2 * cfg.dt);
    err_p = std::max(err_p, (dp - dp_expected[k]).norm());
    err_L = std::max(err_L, (dL - dL_expected[k]).norm());
    max_dp = std::max(max_dp, (dp_expected[k] - d.mass * model.gravity).norm());
    max_dL = std::max(max_dL, dL_expected[k].norm());
  }
  const double W = bs.m * g0;
  std::printf("momentum laws: |dp/dt - (m g + F)| <= %.3g N (W = %.3g N, max |F| %.3g N), "
              "|dL/dt - eq.11| <= %.3g N m (max |dL/dt| %.3g N m)\n",
              err_p, W, max_dp, err_L, max_dL);
  // Tolerances: the central-difference truncation, which scales as dt^2 (measured
  // 3.4e-4 N, 8.3e-5 N, 2.1e-5 N at dt = 2e-4, 1e-4, 5e-5 s; the RK4 error is far
  // smaller): 1e-5 W for the force, 5e-5 N m for the torque (max |dL/dt| ~ 0.7 N m).
  EXPECT_LT(err_p, 1e-5 * W);
  EXPECT_LT(err_L, 5e-5);
}

// ----------------------------------------------------------------------------
// Effective rotational stiffness k_e of a sole.
// ----------------------------------------------------------------------------

TEST(SimContact, EffectiveStiffnessFormula) {
  // Several grids and sizes: k_e,roll = k sum y_i^2, k_e,pitch = k sum x_i^2 with
  // sum x_i^2 = ny L^2 n(n+1)/(12(n-1)) for n = nx (and likewise for y).
  const Model model = floatingBox(BoxSpec{});
  for (auto [nx, ny, L, W, k] : {std::tuple{2, 2, 0.1, 0.05, 2.0e4}, std::tuple{3, 3, 0.1, 0.05, 2.0e4},
                                 std::tuple{5, 2, 0.22, 0.09, 7.5e4}, std::tuple{4, 6, 0.16, 0.07, 1.0e5}}) {
    sim::SoleSpec s = boxSole(nx, ny);
    s.length = L;
    s.width = W;
    s.params.stiffness = k;
    const sim::ContactModel cm(model, {s});
    const Vec3 ke = cm.effectiveStiffness(0);
    const double roll = k * nx * W * W * gridSecondMoment(ny), pitch = k * ny * L * L * gridSecondMoment(nx);
    EXPECT_NEAR(ke.x(), roll, 1e-12 * roll);
    EXPECT_NEAR(ke.y(), pitch, 1e-12 * pitch);
    EXPECT_EQ(ke.z(), 0.0);
  }
  // The default sole (0.10 x 0.05 m, 2 x 2, 2e4 N/m per point): docs/contact.md's worked example.
  const sim::ContactModel cm(model, {boxSole(2, 2)});
  EXPECT_NEAR(cm.effectiveStiffness(0).x(), 4 * 2.0e4 * 0.025 * 0.025, 1e-12);  // 50 N m/rad
  EXPECT_NEAR(cm.effectiveStiffness(0).y(), 4 * 2.0e4 * 0.05 * 0.05, 1e-12);    // 200 N m/rad
}

// A foot on a vertical slider (carrying a 20 kg load) with a roll and a pitch
// joint whose axes pass through the sole centre. A torque actuator tilts the
// foot; at static equilibrium the joint torque equals the contact moment about
// the sole centre, k_e sin(theta) cos(theta) ~ k_e theta.
struct TiltRig {
  Model model;
  double load;
};

TiltRig tiltRig() {
  ModelBuilder b("tilt_rig");
  b.addRoot("base", Inertia::Zero(), false);
  ModelBuilder::JointSpec slide;
  slide.name = "slide";
  slide.type = JointType::Prismatic;
  slide.axis = Vec3::UnitZ();
  b.addLink("base", slide, "carriage", Inertia(20.0, Vec3::Zero(), Mat3::Identity() * 0.1));
  ModelBuilder::JointSpec roll;
  roll.name = "roll";
  roll.axis = Vec3::UnitX();
  b.addLink("carriage", roll, "gimbal", Inertia(0.1, Vec3::Zero(), Mat3::Identity() * 1e-4));
  ModelBuilder::JointSpec pitch;
  pitch.name = "pitch";
  pitch.axis = Vec3::UnitY();
  // The foot's CoM on both axes: gravity makes no moment about them.
  b.addLink("gimbal", pitch, "foot", Inertia(0.5, Vec3::Zero(), boxInertia(0.5, kBoxL, kBoxW, kBoxH)));
  b.addFrame("sole", "foot", Transform::Identity());
  return {b.build(), 20.6};
}

TEST(SimContact, EffectiveStiffnessMeasuredByTilting) {
  const TiltRig rig = tiltRig();
  const Model& model = rig.model;
  const sim::SoleSpec sole = boxSole(3, 3);
  const int N = 9;
  const double k = sole.params.stiffness;
  std::vector<sim::ActuatorSpec> acts(2);
  acts[0].joint = "roll";
  acts[0].mode = sim::ActuatorMode::Torque;
  acts[1].joint = "pitch";
  acts[1].mode = sim::ActuatorMode::Torque;
  const double ke_roll = k * 3 * kBoxW * kBoxW * gridSecondMoment(3);    // 75 N m/rad
  const double ke_pitch = k * 3 * kBoxL * kBoxL * gridSecondMoment(3);   // 300 N m/rad
  for (auto [tau_roll, tau_pitch] : {std::pair{0.0, 3.0}, std::pair{0.5, 0.0}, std::pair{-0.3, -2.0}}) {
    World w(model, std::make_shared<sim::StaticGround>(), {sole}, acts, WorldConfig{});
    ConstantCommands ctrl({tau_roll, tau_pitch});
    w.setController(&ctrl);
    VecX q = VecX::Zero(3);
    q[0] = -rig.load * g0 / (N * k);  // slider at the equilibrium depth
    w.reset(q, VecX::Zero(3));
    for (int i = 0; i < static_cast<int>(2.0 / w.config().dt); ++i) w.stepOrThrow();
    const VecX& qs = w.state().q;
    ASSERT_EQ(w.soleWrenches()[0].points_in_contact, N);
    SCOPED_TRACE("tau = (" + std::to_string(tau_roll) + ", " + std::to_string(tau_pitch) + ")");
    EXPECT_LT(w.state().v.cwiseAbs().maxCoeff(), 1e-9);  // static
    // The weight is carried whatever the tilt.
    EXPECT_NEAR(w.soleWrenches()[0].normal_force, rig.load * g0, 1e-6 * rig.load * g0);
    for (int axis = 0; axis < 2; ++axis) {
      const double tau = axis == 0 ? tau_roll : tau_pitch, th = qs[1 + axis], ke = axis == 0 ? ke_roll : ke_pitch;
      if (tau == 0.0) {
        EXPECT_NEAR(th, 0.0, 1e-9);
        continue;
      }
      const double measured = tau / th;
      std::printf("k_e %s: applied %.3f N m, angle %.6g rad -> %.6g N m/rad (formula %.6g, %.4f %%)\n",
                  axis == 0 ? "roll " : "pitch", tau, th, measured, ke, 100 * (measured / ke - 1));
      EXPECT_NEAR(measured, ke, 0.02 * ke);  // "within a few percent": 2 %
      // The F/T reading (sole frame, foot -> ground) shows the same moment.
      const double m_sensor = w.sensors().ft[0].wrench_sensor.ang()[axis];
      EXPECT_NEAR(m_sensor, tau, 0.02 * std::abs(tau));
    }
  }
}

// ----------------------------------------------------------------------------
// Determinism, checkpoints, the divergence guard, no heap in step().
// ----------------------------------------------------------------------------

// The pendulum_foot robot, floating, sole on its foot, velocity servos on both
// joints driven by a sinusoid, on the tilting floor: every feature of step().
struct PendulumWorld {
  std::unique_ptr<World> world;
  std::unique_ptr<sim::Controller> ctrl;
};

class SineVelocity : public sim::Controller {
 public:
  void update(const sim::SensorReadings& s, sim::Commands& c) override {
    for (size_t i = 0; i < c.value.size(); ++i) c.value[i] = 0.5 * std::sin(2 * M_PI * 2.0 * s.t + i);
  }
};

PendulumWorld pendulumWorld(sim::Integrator integ) {
  Model model = robots::loadUrdfFile(std::string(FULCRUM_SOURCE_DIR) + "/robots/models/pendulum_foot.urdf", {true}).model;
  // Reflected rotor inertia (URDF cannot say it). Without it the light foot makes
  // the explicit velocity loop unstable at dt = 0.25 ms (dt (J/T) (M^-1)_jj > 2,
  // see SimActuator.VelocityLoopExplicitStabilityLimit): the ankle torque chatters
  // between its +-20 N m limits and the foot hops.
  for (int j = 0; j < model.njoints; ++j) model.armature[model.jointV(j)] = 0.05;
  sim::SoleSpec sole;
  sole.name = "sole";
  sole.frame = "foot";
  sole.nx = 3;
  sole.ny = 3;
  std::vector<sim::ActuatorSpec> acts(2);
  acts[0].joint = "ankle";
  acts[1].joint = "knee";
  WorldConfig cfg;
  cfg.integrator = integ;
  auto ground = std::make_shared<sim::TiltingGround>(Vec3::UnitY(), Vec3::Zero(), 15.0 * M_PI / 180.0, 1.0);
  PendulumWorld pw;
  pw.world = std::make_unique<World>(std::move(model), ground, std::vector<sim::SoleSpec>{sole}, acts, cfg);
  pw.ctrl = std::make_unique<SineVelocity>();
  pw.world->setController(pw.ctrl.get());
  VecX q = pw.world->model().neutral();
  q[2] = 0.002;  // 2 mm above the floor
  pw.world->reset(q, VecX::Zero(pw.world->model().nv));
  return pw;
}

TEST(SimContact, DeterministicStateHash) {
  for (sim::Integrator integ : {sim::Integrator::SemiImplicitEuler, sim::Integrator::RK4}) {
    PendulumWorld a = pendulumWorld(integ), b = pendulumWorld(integ);
    ASSERT_EQ(a.world->stateHash(), b.world->stateHash());
    for (int i = 0; i < 2000; ++i) {
      a.world->stepOrThrow();
      b.world->stepOrThrow();
      ASSERT_EQ(a.world->stateHash(), b.world->stateHash()) << sim::integratorName(integ) << " step " << i;
    }
    // The run did something: the foot is on the floor and the joints moved.
    EXPECT_GT(a.world->soleWrenches()[0].normal_force, 1.0);
    EXPECT_GT(std::abs(a.world->state().q[7]) + std::abs(a.world->state().q[8]), 1e-3);
  }
  PendulumWorld e = pendulumWorld(sim::Integrator::SemiImplicitEuler), r = pendulumWorld(sim::Integrator::RK4);
  EXPECT_EQ(e.world->stateHash(), r.world->stateHash());  // same initial state
  for (int i = 0; i < 2000; ++i) {
    e.world->stepOrThrow();
    r.world->stepOrThrow();
    ASSERT_NE(e.world->stateHash(), r.world->stateHash()) << "Euler and RK4 agree bit for bit at step " << i;
  }
}

TEST(SimContact, CheckpointRestoreIsBitIdentical) {
  PendulumWorld a = pendulumWorld(sim::Integrator::RK4);
  for (int i = 0; i < 700; ++i) a.world->stepOrThrow();
  const sim::SimState cp = a.world->save();
  std::vector<std::uint64_t> h;
  for (int i = 0; i < 500; ++i) {
    a.world->stepOrThrow();
    h.push_back(a.world->stateHash());
  }
  a.world->restore(cp);
  for (int i = 0; i < 500; ++i) {
    a.world->stepOrThrow();
    ASSERT_EQ(a.world->stateHash(), h[i]) << "step " << i << " after restore";
  }
}

void expectDivergence(World& w, const std::string& what) {
  SCOPED_TRACE(what);
  long last_good = -1;
  std::uint64_t last_hash = w.stateHash();
  std::vector<double> last_state(w.stateSize()), now(w.stateSize());
  try {
    for (int i = 0; i < 200000; ++i) {
      last_hash = w.stateHash();
      w.getState(last_state.data());
      w.stepOrThrow();
      last_good = w.state().step;
    }
    ADD_FAILURE() << "no SimulationError";
  } catch (const sim::SimulationError& e) {
    const std::string msg = e.what();
    std::printf("%s: %s\n", what.c_str(), msg.c_str());
    EXPECT_EQ(e.step, w.state().step + 1);
    EXPECT_EQ(w.state().step, std::max(last_good, 0L));
    // The whole state is the last good step's: hash and every flat-state entry.
    EXPECT_EQ(w.stateHash(), last_hash);
    w.getState(now.data());
    EXPECT_EQ(now, last_state);
    EXPECT_NE(msg.find("step " + std::to_string(e.step)), std::string::npos) << msg;
    EXPECT_NE(msg.find("t = "), std::string::npos) << msg;
    EXPECT_NEAR(e.time, (w.state().step + 1) * w.config().dt, 1e-12);
    EXPECT_NE(msg.find("v of "), std::string::npos) << msg;
    EXPECT_TRUE(w.state().q.allFinite());
    EXPECT_TRUE(w.state().v.allFinite());
    EXPECT_LE(w.state().v.cwiseAbs().maxCoeff(), w.config().max_velocity);
  }
}

TEST(SimContact, DivergenceGuardHugeStep) {
  // omega_n = sqrt(4 k / m) = 200 rad/s: dt = 20 ms is ten times the Euler limit.
  const Model model = floatingBox(BoxSpec{});
  WorldConfig cfg;
  cfg.dt = 0.02;
  World w(model, std::make_shared<sim::StaticGround>(), {boxSole(2, 2)}, {}, cfg);
  w.reset(floatingQ(Vec3(0, 0, 0.01), Mat3::Identity()), VecX::Zero(6));
  expectDivergence(w, "dt = 0.02 s");
}

TEST(SimContact, DivergenceGuardAbsurdStiffness) {
  const Model model = floatingBox(BoxSpec{});
  sim::ContactParams cp;
  cp.stiffness = 1e12;
  cp.damping = 1e3;
  for (sim::Integrator integ : {sim::Integrator::SemiImplicitEuler, sim::Integrator::RK4}) {
    WorldConfig cfg;
    cfg.integrator = integ;
    World w(model, std::make_shared<sim::StaticGround>(), {boxSole(2, 2, cp)}, {}, cfg);
    w.reset(floatingQ(Vec3(0, 0, 0.001), Mat3::Identity()), VecX::Zero(6));
    expectDivergence(w, std::string("k = 1e12 N/m, ") + sim::integratorName(integ));
  }
}

// ----------------------------------------------------------------------------
// Stable time step of the standing box (docs/contact.md).
// ----------------------------------------------------------------------------

// Linearises the standing box about its settled equilibrium (central
// differences of contact + ABA in the tangent space, anchors frozen), then finds
// the largest dt for which the explicit integrators' linear maps are stable:
//   semi-implicit Euler  [[I + h^2 K, h (I + h C)], [h K, I + h C]]  (spectral radius <= 1)
//   RK4                  |1 + z + z^2/2 + z^3/6 + z^4/24| <= 1,  z = h lambda(A)
// and checks the World against it: stable (the perturbation decays) 3 % below,
// unstable (it grows) 3 % above.
TEST(SimContact, StableTimeStepMatchesLinearAnalysis) {
  const BoxSpec bs;
  const Model model = floatingBox(bs);
  const sim::SoleSpec sole = boxSole(2, 2);  // the default sole
  auto ground = std::make_shared<sim::StaticGround>();
  WorldConfig cfg0;
  cfg0.dt = 1e-4;
  World w0(model, ground, {sole}, {}, cfg0);
  w0.reset(floatingQ(Vec3(0, 0, -bs.m * g0 / (4 * sole.params.stiffness)), Mat3::Identity()), VecX::Zero(6));
  for (int i = 0; i < 20000; ++i) w0.stepOrThrow();
  const VecX q0 = w0.state().q;
  const std::vector<sim::ContactPointState> anchors = w0.state().contact;
  Data d(model);
  std::vector<Force> fext(model.nb);
  std::vector<sim::SoleWrench> out(1);
  const VecX tau = VecX::Zero(6);
  auto acc = [&](const VecX& dq, const VecX& v) {
    std::vector<sim::ContactPointState> pts = anchors;
    forwardKinematics(model, d, integrate(model, q0, dq, 1.0), v);
    w0.contact().compute(model, d, *ground, 0.0, pts, false, fext, out);
    return VecX(abaWithKinematics(model, d, v, tau, &fext));
  };
  MatX K(6, 6), C(6, 6);
  const double e = 1e-7;
  for (int j = 0; j < 6; ++j) {
    VecX dx = VecX::Zero(6);
    dx[j] = e;
    K.col(j) = (acc(dx, VecX::Zero(6)) - acc(-dx, VecX::Zero(6))) / (2 * e);
    C.col(j) = (acc(VecX::Zero(6), dx) - acc(VecX::Zero(6), -dx)) / (2 * e);
  }
  MatX A = MatX::Zero(12, 12);
  A.topRightCorner(6, 6).setIdentity();
  A.bottomLeftCorner(6, 6) = K;
  A.bottomRightCorner(6, 6) = C;
  const Eigen::VectorXcd lam = Eigen::EigenSolver<MatX>(A).eigenvalues();
  ASSERT_LT(lam.real().maxCoeff(), 0.0);  // the continuous system is stable
  const MatX I6 = MatX::Identity(6, 6);
  auto rho = [&](sim::Integrator integ, double h) {
    if (integ == sim::Integrator::RK4) {
      double r = 0.0;
      for (int i = 0; i < lam.size(); ++i) {
        const std::complex<double> z = h * lam[i];
        r = std::max(r, std::abs(1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0));
      }
      return r;
    }
    MatX M(12, 12);
    M << I6 + h * h * K, h * (I6 + h * C), h * K, I6 + h * C;
    return Eigen::EigenSolver<MatX>(M).eigenvalues().cwiseAbs().maxCoeff();
  };
  for (sim::Integrator integ : {sim::Integrator::SemiImplicitEuler, sim::Integrator::RK4}) {
    double h = 1e-5;
    while (rho(integ, h * 1.0005) <= 1.0) h *= 1.0005;
    const double limit = h;
    std::printf("standing box, default sole: %s linear stability limit dt = %.4g ms (fastest eigenvalue %.1f /s); "
                "spectral radius at 1.03x: %.5f\n",
                sim::integratorName(integ), limit * 1e3, lam.cwiseAbs().maxCoeff(), rho(integ, 1.03 * limit));
    for (double factor : {0.97, 1.03}) {
      WorldConfig cfg;
      cfg.dt = factor * limit;
      cfg.integrator = integ;
      World w(model, ground, {sole}, {}, cfg);
      VecX v0 = VecX::Zero(6);
      v0 << 0.02, -0.02, 0.01, 0.002, 0.0, 0.002;  // a kick small enough not to slip
      w.reset(q0, v0);
      double vmax_late = 0.0;
      long not_stuck = 0;  // steps with a point slipping or lifted
      bool diverged = false;
      const int n = static_cast<int>(2.0 / cfg.dt);
      try {
        for (int i = 0; i < n; ++i) {
          w.stepOrThrow();
          if (w.soleWrenches()[0].status != FootContact::Touching) ++not_stuck;
          if (i > n / 2) vmax_late = std::max(vmax_late, w.state().v.cwiseAbs().maxCoeff());
        }
      } catch (const sim::SimulationError&) {
        diverged = true;
      }
      SCOPED_TRACE(std::string(sim::integratorName(integ)) + " at " + std::to_string(factor) + " x the linear limit");
      if (factor < 1.0) {
        // Stable: the kick decays with every point stuck.
        EXPECT_FALSE(diverged);
        EXPECT_EQ(not_stuck, 0);
        EXPECT_LT(vmax_late, 1e-6);
      } else {
        // Unstable: the rocking mode grows until the Coulomb limit caps the
        // tangential springs; the box then creeps, sliding, instead of standing.
        EXPECT_TRUE(diverged || not_stuck > n / 2) << not_stuck << " of " << n << " steps not stuck";
      }
    }
  }
}

// The measurement quoted in docs/contact.md (run it with
// --gtest_also_run_disabled_tests --gtest_filter=*MeasureLargestStableDt*):
// bisection on dt for the standing box (kicked as above, 2 s), stable = the
// kick decays below 1e-6 with every point stuck at every step.
bool standsStill(const Model& model, const sim::SoleSpec& sole, const BoxSpec& bs, sim::Integrator integ, double dt) {
  WorldConfig cfg;
  cfg.dt = dt;
  cfg.integrator = integ;
  World w(model, std::make_shared<sim::StaticGround>(), {sole}, {}, cfg);
  VecX v0 = VecX::Zero(6);
  v0 << 0.02, -0.02, 0.01, 0.002, 0.0, 0.002;
  const int N = sole.nx * sole.ny;
  w.reset(floatingQ(Vec3(0, 0, -bs.m * g0 / (N * sole.params.stiffness)), Mat3::Identity()), v0);
  const int n = static_cast<int>(2.0 / dt);
  try {
    for (int i = 0; i < n; ++i) {
      w.stepOrThrow();
      if (i > 0 && w.soleWrenches()[0].status != FootContact::Touching) return false;
    }
  } catch (const sim::SimulationError&) {
    return false;
  }
  return w.state().v.cwiseAbs().maxCoeff() < 1e-6;
}

TEST(SimContact, DISABLED_MeasureLargestStableDt) {
  for (int grid : {2, 3}) {
    for (double mass : {2.0, 20.0}) {
      BoxSpec bs;
      bs.m = mass;
      const Model model = floatingBox(bs);
      const sim::SoleSpec sole = boxSole(grid, grid);
      for (sim::Integrator integ : {sim::Integrator::SemiImplicitEuler, sim::Integrator::RK4}) {
        double lo = 1e-4, hi = 0.0;
        for (double dt = 1e-4; dt < 0.05; dt *= 1.05) {
          if (!standsStill(model, sole, bs, integ, dt)) {
            hi = dt;
            break;
          }
          lo = dt;
        }
        for (int it = 0; it < 20 && hi > 0.0; ++it) {
          const double mid = 0.5 * (lo + hi);
          (standsStill(model, sole, bs, integ, mid) ? lo : hi) = mid;
        }
        std::printf("box %.0f kg, %dx%d sole (k = %.0f N/m per point): %s largest stable dt = %.4g ms\n", mass, grid,
                    grid, sole.params.stiffness, sim::integratorName(integ), lo * 1e3);
      }
    }
  }
}

TEST(SimContact, NoHeapAllocationInStep) {
  {  // the hook works in this binary
    AllocCounter c;
    auto* p = new std::vector<double>(17);
    const long n = c.stop();
    delete p;
    ASSERT_GE(n, 1);
  }
  for (sim::Integrator integ : {sim::Integrator::SemiImplicitEuler, sim::Integrator::RK4}) {
    PendulumWorld pw = pendulumWorld(integ);
    for (int i = 0; i < 100; ++i) pw.world->stepOrThrow();  // warm-up
    pw.world->applyExternalWrench(2, Force(Vec3(0, 0.1, 0), Vec3(1, 0, 0)));
    AllocCounter c;
    for (int i = 0; i < 1000; ++i) pw.world->stepOrThrow();
    const long n = c.stop();
    EXPECT_EQ(n, 0) << sim::integratorName(integ) << ": heap allocations in 1000 steps";
    // Contact and actuators were active.
    EXPECT_GT(pw.world->soleWrenches()[0].points_in_contact, 0);
    EXPECT_GT(pw.world->jointTorques().tail(2).cwiseAbs().maxCoeff(), 0.0);
  }
}

}  // namespace
}  // namespace fulcrum::test
