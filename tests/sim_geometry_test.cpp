// Collision geometry against the ground (docs/contact.md, "Collision
// geometry"), checked against closed forms: the rest sink of a sphere and a
// box, a ball and a cylinder rolling down a slope at g sin(theta) / (1 + I /
// (m r^2)) (the tangential element anchored to the slip, not to a material
// point, does not brake them), a box sticking below the friction angle and
// sliding above it at g (sin(theta) - mu cos(theta)); the broad phase, the
// flat state and bad geometry.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fulcrum/engine/model.h"
#include "fulcrum/sim/world.h"

namespace fulcrum::test {
namespace {

using sim::GeometryKind;
using sim::GeometrySpec;
using sim::World;
using sim::WorldConfig;

constexpr double kG = 9.81;

// One floating rigid body "body" of mass m and inertia I (about its CoM, at
// the link origin), carrying one geometry.
Model floatingBody(double m, const Mat3& I) {
  ModelBuilder b("body");
  b.addRoot("body", Inertia(m, Vec3::Zero(), I), true);
  return b.build();
}

GeometrySpec geometry(GeometryKind kind, double k, double mu) {
  GeometrySpec g;
  g.name = "g";
  g.frame = "body";
  g.kind = kind;
  g.params.stiffness = k;
  g.params.damping = 2.0 * std::sqrt(k) * 0.5;  // light damping per slot
  g.params.tangential_stiffness = k;
  g.params.tangential_damping = 2.0 * std::sqrt(k) * 0.5;
  g.params.friction = mu;
  return g;
}

// A static ground tilted by theta about world y: "downhill" is +x of the
// ground frame turned, i.e. along (cos theta, 0, -sin theta).
std::shared_ptr<const sim::Ground> incline(double theta) {
  return std::make_shared<sim::StaticGround>(
      Transform(Eigen::AngleAxisd(theta, Vec3::UnitY()).toRotationMatrix(), Vec3::Zero()));
}

WorldConfig config(double dt) {
  WorldConfig c;
  c.dt = dt;
  c.control_every = 1;
  return c;
}

// q of a floating body at world position p, orientation R, at rest.
VecX pose(const Model& m, const Vec3& p, const Mat3& R = Mat3::Identity()) {
  VecX q = m.neutral();
  const Eigen::Quaterniond o(R);
  q.segment<3>(0) = p;
  q[3] = o.w();
  q[4] = o.x();
  q[5] = o.y();
  q[6] = o.z();
  return q;
}

void stepFor(World& w, double seconds) {
  const long n = std::lround(seconds / w.config().dt);
  for (long i = 0; i < n; ++i) ASSERT_EQ(w.step(), sim::StepStatus::Ok) << w.lastError();
}

TEST(SimGeometry, SphereRestsAtItsStaticSink) {
  const double m = 2.0, r = 0.05, k = 1e5;
  const Model model = floatingBody(m, Mat3::Identity() * 0.4 * m * r * r);
  GeometrySpec g = geometry(GeometryKind::Sphere, k, 0.8);
  g.radius = r;
  World w(model, std::make_shared<sim::StaticGround>(), {}, {}, config(1e-4), {}, {g});
  ASSERT_EQ(w.contact().numGeometryPoints(), 1);
  w.reset(pose(model, Vec3(0.3, -0.2, r)), VecX::Zero(model.nv));
  stepFor(w, 3.0);
  const double sink = m * kG / k;
  EXPECT_NEAR(w.state().q[2], r - sink, 1e-9 * r);
  EXPECT_NEAR(w.state().q[0], 0.3, 1e-12);
  EXPECT_NEAR(w.state().q[1], -0.2, 1e-12);
  const sim::GeometryContact& c = w.geometryContacts()[0];
  EXPECT_EQ(c.status, sim::PointContact::Touching);
  EXPECT_NEAR(c.depth, sink, 1e-9 * sink);
  EXPECT_NEAR(c.force.z(), m * kG, 1e-6);
  EXPECT_NEAR(c.point.z(), 0.0, 1e-15);  // on the ground surface
}

TEST(SimGeometry, BoxRestsOnItsEightCornersAtTheSinkOfFour) {
  // Lying flat, the four bottom corners carry the weight: k d = m g / 4.
  const double m = 3.0, k = 5e4;
  const Vec3 size(0.2, 0.1, 0.06);
  const Model model = floatingBody(m, Vec3(m * (size.y() * size.y() + size.z() * size.z()) / 12.0,
                                           m * (size.x() * size.x() + size.z() * size.z()) / 12.0,
                                           m * (size.x() * size.x() + size.y() * size.y()) / 12.0)
                                          .asDiagonal());
  GeometrySpec g = geometry(GeometryKind::Box, k, 0.8);
  g.size = size;
  World w(model, std::make_shared<sim::StaticGround>(), {}, {}, config(1e-4), {}, {g});
  ASSERT_EQ(w.contact().numGeometryPoints(), 8);
  w.reset(pose(model, Vec3(0.0, 0.0, 0.5 * size.z())), VecX::Zero(model.nv));
  stepFor(w, 3.0);
  EXPECT_NEAR(w.state().q[2], 0.5 * size.z() - m * kG / (4.0 * k), 1e-9);
  int touching = 0;
  for (const sim::GeometryContact& c : w.geometryContacts()) touching += c.status != sim::PointContact::Lifted;
  EXPECT_EQ(touching, 4);
}

// Rolls a body down a slope of angle theta from rest and returns its
// acceleration along the slope (from the displacement over [t1, t2] after a
// settling of t1, fitted as s = s1 + v1 dt + a dt^2 / 2 with the velocity at
// t1 from the state).
double slopeAcceleration(World& w, double theta, double t1, double t2) {
  const Vec3 down(std::cos(theta), 0.0, -std::sin(theta));
  stepFor(w, t1);
  const Vec3 p1 = w.state().q.segment<3>(0);
  const Eigen::Quaterniond o1(w.state().q[3], w.state().q[4], w.state().q[5], w.state().q[6]);
  const double v1 = (o1.toRotationMatrix() * w.state().v.segment<3>(3)).dot(down);
  stepFor(w, t2 - t1);
  const double s = (Vec3(w.state().q.segment<3>(0)) - p1).dot(down);
  const double T = t2 - t1;
  return 2.0 * (s - v1 * T) / (T * T);
}

TEST(SimGeometry, BallRollsDownASlopeAtFiveSeventhsOfGSinTheta) {
  const double m = 1.0, r = 0.05, k = 1e6, theta = 10.0 * M_PI / 180.0;
  const Model model = floatingBody(m, Mat3::Identity() * 0.4 * m * r * r);
  GeometrySpec g = geometry(GeometryKind::Sphere, k, 0.8);
  g.radius = r;
  World w(model, incline(theta), {}, {}, config(5e-5), {}, {g});
  // Resting on the slope at its static sink along the normal.
  const Vec3 normal = Eigen::AngleAxisd(theta, Vec3::UnitY()).toRotationMatrix().col(2);
  const double sink = m * kG * std::cos(theta) / k;
  w.reset(pose(model, (r - sink) * normal), VecX::Zero(model.nv));
  const double a = slopeAcceleration(w, theta, 0.1, 0.5);
  const double rolling = kG * std::sin(theta) / (1.0 + 0.4);
  EXPECT_NEAR(a / rolling, 1.0, 2e-3) << "a = " << a << ", rolling " << rolling << ", sliding " << kG * std::sin(theta);
  // Rolling without slipping: the contact point's slip is the tangential
  // element's elongation rate, and the elongation stays within the static one.
  EXPECT_EQ(w.geometryContacts()[0].status, sim::PointContact::Touching);
  const double f_static = m * kG * std::sin(theta) * 0.4 / 1.4;  // the friction force rolling needs
  EXPECT_NEAR(w.state().contact[0].anchor.norm() * k, f_static, 0.02 * f_static);
}

TEST(SimGeometry, CylinderRollsDownASlopeAtTwoThirdsOfGSinTheta) {
  const double m = 2.0, r = 0.04, L = 0.12, k = 1e6, theta = 8.0 * M_PI / 180.0;
  // The cylinder's axis (geometry z) along the body's y, across the slope.
  const double Iaxis = 0.5 * m * r * r, Iperp = m * (3.0 * r * r + L * L) / 12.0;
  const Model model = floatingBody(m, Vec3(Iperp, Iaxis, Iperp).asDiagonal());
  GeometrySpec g = geometry(GeometryKind::Cylinder, k, 0.8);
  g.radius = r;
  g.length = L;
  g.placement = Transform(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()).toRotationMatrix(), Vec3::Zero());
  World w(model, incline(theta), {}, {}, config(5e-5), {}, {g});
  ASSERT_EQ(w.contact().numGeometryPoints(), 6);
  const Vec3 normal = Eigen::AngleAxisd(theta, Vec3::UnitY()).toRotationMatrix().col(2);
  const double sink = m * kG * std::cos(theta) / (2.0 * k);  // the two caps' lowest rim points
  w.reset(pose(model, (r - sink) * normal, Eigen::AngleAxisd(theta, Vec3::UnitY()).toRotationMatrix()),
          VecX::Zero(model.nv));
  const double a = slopeAcceleration(w, theta, 0.1, 0.5);
  const double rolling = kG * std::sin(theta) / (1.0 + 0.5);
  EXPECT_NEAR(a / rolling, 1.0, 2e-3) << "a = " << a << ", rolling " << rolling;
  // It rolls straight: no drift along its axis.
  EXPECT_NEAR(w.state().q[1], 0.0, 1e-9);
}

TEST(SimGeometry, BoxSticksBelowTheFrictionAngleAndSlidesAboveIt) {
  const double m = 1.5, k = 2e5, mu = 0.5;
  const Vec3 size(0.1, 0.1, 0.05);
  const Model model = floatingBody(m, Mat3::Identity() * m * 0.1 * 0.1 / 6.0);
  GeometrySpec g = geometry(GeometryKind::Box, k, mu);
  g.size = size;
  for (const double deg : {20.0, 35.0}) {
    SCOPED_TRACE(deg);
    const double theta = deg * M_PI / 180.0;
    const Mat3 RG = Eigen::AngleAxisd(theta, Vec3::UnitY()).toRotationMatrix();
    World w(model, incline(theta), {}, {}, config(1e-4), {}, {g});
    const double sink = m * kG * std::cos(theta) / (4.0 * k);
    w.reset(pose(model, (0.5 * size.z() - sink) * RG.col(2), RG), VecX::Zero(model.nv));
    if (std::tan(theta) < mu) {
      stepFor(w, 1.0);
      const Vec3 p1 = w.state().q.segment<3>(0);
      stepFor(w, 1.0);
      // Stuck: it does not creep (the elongation holds the weight's share).
      EXPECT_LT((Vec3(w.state().q.segment<3>(0)) - p1).norm(), 1e-9);
      EXPECT_LT(w.state().v.norm(), 1e-6);
      for (const sim::GeometryContact& c : w.geometryContacts())
        EXPECT_NE(c.status, sim::PointContact::Sliding);
    } else {
      const double a = slopeAcceleration(w, theta, 0.1, 0.4);
      const double sliding = kG * (std::sin(theta) - mu * std::cos(theta));
      EXPECT_NEAR(a / sliding, 1.0, 2e-3) << "a = " << a << ", expected " << sliding;
      for (const sim::GeometryContact& c : w.geometryContacts())
        if (c.status != sim::PointContact::Lifted) EXPECT_EQ(c.status, sim::PointContact::Sliding);
    }
  }
}

// The coefficient of restitution of the clipped spring-damper. Without
// gravity, a sphere meeting the ground at v0 has depth x(t) = (v0 / w_d)
// e^(-z w t) sin(w_d t) until the force k x + c x' (no adhesion) falls to 0:
// w^2 x + 2 z w x' = 0 gives tan(w_d t*) = -2 z sqrt(1 - z^2) / (1 - 2 z^2),
// and the rebound is x'(t*) = v0 e^(-z w t*) (cos(w_d t*) - (z w / w_d) sin(w_d t*)).
// It leaves before x = 0, before the unclipped damper would pull it back, so e
// is above the unclipped e^(-z pi / sqrt(1 - z^2)).
TEST(SimGeometry, DropReboundsWithTheClippedSpringDampersRestitution) {
  const double m = 1.0, r = 0.05, k = 1e5, v0 = 1.0;
  Model model = floatingBody(m, Mat3::Identity() * 0.4 * m * r * r);
  model.gravity = Vec3::Zero();
  for (const double zeta : {0.05, 0.2, 0.4}) {
    SCOPED_TRACE(zeta);
    const double w = std::sqrt(k / m), wd = w * std::sqrt(1.0 - zeta * zeta);
    GeometrySpec g = geometry(GeometryKind::Sphere, k, 0.8);
    g.radius = r;
    g.params.damping = 2.0 * zeta * std::sqrt(k * m);
    World world(model, std::make_shared<sim::StaticGround>(), {}, {}, config(2e-6), {}, {g});
    VecX v = VecX::Zero(model.nv);
    v[5] = -v0;  // body-frame linear z = world z (upright)
    world.reset(pose(model, Vec3(0.0, 0.0, r)), v);
    bool touched = false;
    double rebound = 0.0;
    for (long i = 0; i < 100000; ++i) {
      ASSERT_EQ(world.step(), sim::StepStatus::Ok);
      const bool touching = world.geometryContacts()[0].status != sim::PointContact::Lifted;
      if (touching) touched = true;
      if (touched && !touching) {
        rebound = world.state().v[5];
        break;
      }
    }
    ASSERT_TRUE(touched);
    const double ts = (M_PI - std::atan(2.0 * zeta * std::sqrt(1.0 - zeta * zeta) / (1.0 - 2.0 * zeta * zeta))) / wd;
    const double e = std::exp(-zeta * w * ts) * std::abs(std::cos(wd * ts) - zeta * w / wd * std::sin(wd * ts));
    EXPECT_NEAR(rebound / v0, e, 2e-3 * e) << "e = " << rebound / v0 << ", closed form " << e << ", unclipped "
                                            << std::exp(-zeta * M_PI / std::sqrt(1.0 - zeta * zeta));
    EXPECT_GT(e, std::exp(-zeta * M_PI / std::sqrt(1.0 - zeta * zeta)));
  }
}

TEST(SimGeometry, BroadPhaseFlatStateAndDeterminism) {
  const double m = 1.0, r = 0.05;
  const Model model = floatingBody(m, Mat3::Identity() * 0.4 * m * r * r);
  GeometrySpec ball = geometry(GeometryKind::Sphere, 1e5, 0.8);
  ball.radius = r;
  GeometrySpec box = geometry(GeometryKind::Box, 1e5, 0.8);
  box.name = "box";
  box.size = Vec3(0.05, 0.05, 0.05);
  box.placement = Transform(Mat3::Identity(), Vec3(0.0, 0.0, 0.2));
  auto make = [&] {
    auto w = std::make_unique<World>(model, std::make_shared<sim::StaticGround>(), std::vector<sim::SoleSpec>{},
                                     std::vector<sim::ActuatorSpec>{}, config(1e-4), std::vector<std::string>{},
                                     std::vector<GeometrySpec>{ball, box});
    VecX v = VecX::Zero(model.nv);
    v[0] = 3.0;  // tumbling about x
    v[3] = 0.5;
    w->reset(pose(model, Vec3(0.0, 0.0, 0.3)), v);
    return w;
  };
  auto a = make(), b = make();
  EXPECT_EQ(a->stateSize(), World(model, std::make_shared<sim::StaticGround>(), {}, {}, config(1e-4)).stateSize() + 4 * 9);
  // Falling from 0.3 m: nothing touches until the ball does.
  ASSERT_EQ(a->step(), sim::StepStatus::Ok);
  for (const sim::GeometryContact& c : a->geometryContacts()) EXPECT_EQ(c.status, sim::PointContact::Lifted);
  stepFor(*a, 1.0);
  stepFor(*b, 1.0);
  stepFor(*b, 1e-4);
  EXPECT_EQ(a->stateHash(), b->stateHash());
  int touching = 0;
  for (const sim::GeometryContact& c : a->geometryContacts()) touching += c.status != sim::PointContact::Lifted;
  EXPECT_GT(touching, 0);
  // The flat state carries the slots: restored into a fresh world, the future is the same.
  std::vector<double> x(a->stateSize());
  a->getState(x.data());
  auto c = make();
  ASSERT_TRUE(c->setState(x.data(), x.size())) << c->lastError();
  stepFor(*a, 0.2);
  stepFor(*c, 0.2);
  EXPECT_EQ(a->stateHash(), c->stateHash());
}

TEST(SimGeometry, BadGeometryIsOneClearError) {
  const Model model = floatingBody(1.0, Mat3::Identity() * 1e-3);
  auto expectError = [&](GeometrySpec g, const std::string& what) {
    try {
      World w(model, std::make_shared<sim::StaticGround>(), {}, {}, config(1e-4), {}, {g});
      ADD_FAILURE() << "no error for " << what;
    } catch (const ModelError& e) {
      EXPECT_EQ(std::string(e.what()), what);
    }
  };
  GeometrySpec s = geometry(GeometryKind::Sphere, 1e5, 0.8);
  s.radius = 0.0;
  expectError(s, "geometry 'g': radius must be positive and finite, got 0");
  s.radius = 0.1;
  s.frame = "nowhere";
  expectError(s, "geometry 'g': unknown frame 'nowhere' in model 'body'");
  GeometrySpec b = geometry(GeometryKind::Box, 1e5, 0.8);
  b.size = Vec3(0.1, -0.1, 0.1);
  expectError(b, "geometry 'g': size y must be positive and finite, got -0.10000000000000001");
  GeometrySpec c = geometry(GeometryKind::Convex, 1e5, 0.8);
  c.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
  expectError(c, "geometry 'g': a convex hull needs 4 or more vertices not on one plane (4 given, all on one plane or line)");
  c.vertices.resize(3);
  expectError(c, "geometry 'g': a convex hull needs 4 or more vertices not on one plane (3 given)");
  GeometrySpec p = geometry(GeometryKind::Sphere, 1e5, -0.1);
  p.radius = 0.1;
  expectError(p, "geometry 'g': friction must be finite and >= 0");
}

}  // namespace
}  // namespace fulcrum::test
