// ODE 0.16 adapter: a step-time peer only. ODE is a maximal-coordinate engine
// (bodies + joint constraints solved by an LCP each step), with no
// reduced-coordinate dynamics to compare; it is here so the step benchmark can
// show what a constraint-based step costs on the same robots.
//
// Model: the urdfdom body tree (urdf_tree.h, fixed joints welded); one ODE
// body per body, placed at its world CoM with the body's axes and the welded
// inertia about the CoM (ODE bodies must have their CoM at the origin);
// revolute and continuous joints are hinges, prismatic joints sliders,
// attached at q = 0. A fixed base's root is ODE's static environment (body 0).
// setState places every body (pose, linear CoM velocity, angular velocity)
// from the canonical state by the tree's own kinematics. step() is
// dWorldStep (ODE's "big matrix" solver), gravity on, no contacts, default
// ERP / CFM. Nothing else (FD, ID, M, CoM, state read-back) is offered.
#include <memory>
#include <stdexcept>
#include <vector>

#include <ode/ode.h>

#include "bench/peers/peer.h"
#include "bench/peers/peer_factories.h"
#include "bench/peers/urdf_tree.h"

namespace fulcrum::peers {
namespace {

struct OdeInit {
  OdeInit() { dInitODE2(0); }
  ~OdeInit() { dCloseODE(); }
};

Mat3 axisRotation(const Vec3& a, double q) { return Eigen::AngleAxisd(q, a).toRotationMatrix(); }

class OdePeer final : public Peer {
 public:
  explicit OdePeer(const PeerSpec& spec) : floating_(spec.floating), tree_(readUrdfTree(spec.urdf)) {
    static OdeInit init;
    world_ = dWorldCreate();
    dWorldSetGravity(world_, spec.gravity.x(), spec.gravity.y(), spec.gravity.z());
    const int n = static_cast<int>(tree_.size());
    body_.assign(n, nullptr);
    jointOf_.assign(spec.joints.size(), -1);
    for (int b = 1; b < n; ++b)
      for (std::size_t j = 0; j < spec.joints.size(); ++j)
        if (spec.joints[j] == tree_[b].joint) jointOf_[j] = b;
    for (std::size_t j = 0; j < spec.joints.size(); ++j)
      if (jointOf_[j] < 0) throw std::runtime_error("ode: no joint '" + spec.joints[j] + "'");
    nv_ = (floating_ ? 6 : 0) + static_cast<int>(spec.joints.size());
    for (int b = floating_ ? 0 : 1; b < n; ++b) {
      const UrdfBody& B = tree_[b];
      if (!(B.mass > 0.0)) throw std::runtime_error("ode: body '" + B.link + "' has no mass");
      body_[b] = dBodyCreate(world_);
      dMass m;
      dMassSetParameters(&m, B.mass, 0, 0, 0, B.Ic(0, 0), B.Ic(1, 1), B.Ic(2, 2), B.Ic(0, 1), B.Ic(0, 2),
                         B.Ic(1, 2));
      dBodySetMass(body_[b], &m);
      dBodySetGyroscopicMode(body_[b], 1);
    }
    // Joints at the neutral configuration.
    CanonicalState s0;
    s0.qj = VecX::Zero(spec.joints.size());
    s0.vj = VecX::Zero(spec.joints.size());
    place(s0);
    for (int b = 1; b < n; ++b) {
      const UrdfBody& B = tree_[b];
      const Vec3 o = X_[b].p, a = X_[b].R * B.axis;
      dJointID j;
      if (B.type == UrdfBody::Joint::Revolute) {
        j = dJointCreateHinge(world_, nullptr);
        dJointAttach(j, body_[b], body_[B.parent]);
        dJointSetHingeAnchor(j, o.x(), o.y(), o.z());
        dJointSetHingeAxis(j, a.x(), a.y(), a.z());
      } else {
        j = dJointCreateSlider(world_, nullptr);
        dJointAttach(j, body_[b], body_[B.parent]);
        dJointSetSliderAxis(j, a.x(), a.y(), a.z());
      }
    }
  }
  ~OdePeer() override { dWorldDestroy(world_); }
  std::string name() const override { return "ode"; }
  unsigned capabilities() const override { return kStep; }
  std::string integrator() const override { return "dWorldStep (semi-implicit, LCP constraint solve)"; }

  void setState(const CanonicalState& s) override { place(s); }
  void step(double dt) override { dWorldStep(world_, dt); }

  void forwardDynamics(const VecX&, VecX&) override { no("forward dynamics"); }
  void inverseDynamics(const VecX&, VecX&) override { no("inverse dynamics"); }
  void massMatrix(MatX&) override { no("the mass matrix"); }
  Vec3 com() override { no("the CoM"); }
  Vec3 comVelocity() override { no("the CoM velocity"); }
  Vec3 linearMomentum() override { no("momentum"); }
  Vec3 angularMomentum() override { no("momentum"); }
  CanonicalState state() override { no("reduced coordinates"); }

 private:
  [[noreturn]] static void no(const char* what) { throw std::runtime_error(std::string("ode: no ") + what); }

  // World pose and velocity of every body from the canonical state, then
  // written into the ODE bodies (CoM position and velocity).
  void place(const CanonicalState& s) {
    const int n = static_cast<int>(tree_.size());
    X_.resize(n);
    w_.resize(n);
    vo_.resize(n);
    std::vector<double> q(n, 0.0), qd(n, 0.0);
    for (std::size_t j = 0; j < jointOf_.size(); ++j) {
      q[jointOf_[j]] = s.qj[j];
      qd[jointOf_[j]] = s.vj[j];
    }
    if (floating_) {
      X_[0] = Transform(s.base_quat.normalized().toRotationMatrix(), s.base_pos);
      w_[0] = s.base_ang_vel;
      vo_[0] = s.base_lin_vel;
    } else {
      X_[0] = Transform();
      w_[0].setZero();
      vo_[0].setZero();
    }
    for (int b = 1; b < n; ++b) {
      const UrdfBody& B = tree_[b];
      const int p = B.parent;
      Transform J;
      if (B.type == UrdfBody::Joint::Revolute) J.R = axisRotation(B.axis, q[b]);
      else J.p = B.axis * q[b];
      X_[b] = X_[p] * B.X_parent_joint * J;
      const Vec3 a = X_[b].R * B.axis;
      w_[b] = w_[p];
      vo_[b] = vo_[p] + w_[p].cross(X_[b].p - X_[p].p);
      if (B.type == UrdfBody::Joint::Revolute) w_[b] += a * qd[b];
      else vo_[b] += a * qd[b];
    }
    for (int b = 0; b < n; ++b) {
      if (!body_[b]) continue;
      const Vec3 c = X_[b].actPoint(tree_[b].com);
      const Vec3 vc = vo_[b] + w_[b].cross(c - X_[b].p);
      dMatrix3 R;
      for (int i = 0; i < 3; ++i) {
        for (int k = 0; k < 3; ++k) R[4 * i + k] = X_[b].R(i, k);
        R[4 * i + 3] = 0.0;
      }
      dBodySetPosition(body_[b], c.x(), c.y(), c.z());
      dBodySetRotation(body_[b], R);
      dBodySetLinearVel(body_[b], vc.x(), vc.y(), vc.z());
      dBodySetAngularVel(body_[b], w_[b].x(), w_[b].y(), w_[b].z());
    }
  }

  bool floating_;
  std::vector<UrdfBody> tree_;
  dWorldID world_ = nullptr;
  std::vector<dBodyID> body_;
  std::vector<int> jointOf_;
  std::vector<Transform> X_;
  std::vector<Vec3> w_, vo_;
};

}  // namespace

std::unique_ptr<Peer> makeOdePeer(const PeerSpec& spec) { return std::make_unique<OdePeer>(spec); }

}  // namespace fulcrum::peers
