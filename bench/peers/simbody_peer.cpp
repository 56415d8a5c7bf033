// Simbody 3.7 adapter, built from urdfdom (urdf_tree.h: fixed joints welded,
// one Simbody mobilized body per Fulcrum-style body).
//
// Mobilizers: root Free (floating) or Weld to Ground (fixed); revolute and
// continuous joints are Pin mobilizers, which turn about the common Z axis of
// their F and M frames, so F = X_parent_joint * A and M = A with A a rotation
// taking Z to the joint axis (at q = 0 the body frame is the joint frame, as
// in URDF); prismatic joints are Slider mobilizers (common X axis, aligned
// the same way). MassProperties take the inertia about the BODY ORIGIN:
// Io = Ic + m (|c|^2 1 - c c').
//
// Conventions: the Free mobilizer's q is [quaternion wxyz, p] and its u is
// [w, pdot] in Ground (the parent frame), i.e. the canonical velocity; udot
// = d/dt u, and mobility forces are the dual (canonical forces). No
// conversion beyond reordering by joint name. Gravity enters FD and ID as
// body forces [c_G x m g; m g] at each body origin (Ground axes), and the
// step through Force::Gravity. Simbody adds no damping or limits.
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include <Simbody.h>

#include "bench/peers/peer.h"
#include "bench/peers/peer_factories.h"
#include "bench/peers/urdf_tree.h"

namespace fulcrum::peers {
namespace {

SimTK::Vec3 sv(const Vec3& x) { return SimTK::Vec3(x.x(), x.y(), x.z()); }
Vec3 ev(const SimTK::Vec3& x) { return Vec3(x[0], x[1], x[2]); }
SimTK::Mat33 sm(const Mat3& A) {
  SimTK::Mat33 M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = A(i, j);
  return M;
}
SimTK::Transform st(const Transform& X) { return SimTK::Transform(SimTK::Rotation(sm(X.R), true), sv(X.p)); }

// A rotation whose column k is the unit vector a.
Mat3 alignAxis(const Vec3& a, int k) {
  Vec3 t = std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  Vec3 b1 = a.cross(t).normalized();
  Vec3 b2 = a.cross(b1);
  Mat3 R;
  R.col(k) = a;
  R.col((k + 1) % 3) = b1;
  R.col((k + 2) % 3) = b2;
  return R;
}

class SimbodyPeer final : public Peer {
 public:
  explicit SimbodyPeer(const PeerSpec& spec)
      : floating_(spec.floating), matter_(system_), forces_(system_),
        gravity_(forces_, matter_, sv(spec.gravity)), g_(spec.gravity) {
    const std::vector<UrdfBody> tree = readUrdfTree(spec.urdf);
    for (const UrdfBody& b : tree) {
      const Vec3 c = b.com;
      const Mat3 Io = b.Ic + b.mass * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
      SimTK::Body::Rigid body(SimTK::MassProperties(b.mass, sv(c), SimTK::Inertia(sm(Io))));
      SimTK::MobilizedBodyIndex id;
      if (b.parent < 0) {
        if (floating_)
          id = SimTK::MobilizedBody::Free(matter_.updGround(), SimTK::Transform(), body, SimTK::Transform())
                   .getMobilizedBodyIndex();
        else
          id = SimTK::MobilizedBody::Weld(matter_.updGround(), SimTK::Transform(), body, SimTK::Transform())
                   .getMobilizedBodyIndex();
      } else if (b.type == UrdfBody::Joint::Revolute) {
        const Mat3 A = alignAxis(b.axis, 2);
        id = SimTK::MobilizedBody::Pin(matter_.updMobilizedBody(index_[b.parent]),
                                       st(b.X_parent_joint * Transform(A, Vec3::Zero())), body,
                                       st(Transform(A, Vec3::Zero())))
                 .getMobilizedBodyIndex();
      } else {
        const Mat3 A = alignAxis(b.axis, 0);
        id = SimTK::MobilizedBody::Slider(matter_.updMobilizedBody(index_[b.parent]),
                                          st(b.X_parent_joint * Transform(A, Vec3::Zero())), body,
                                          st(Transform(A, Vec3::Zero())))
                 .getMobilizedBodyIndex();
      }
      mass_.push_back(b.mass);
      com_.push_back(c);
      index_.push_back(id);
    }
    system_.realizeTopology();
    state_ = system_.getDefaultState();
    system_.realize(state_, SimTK::Stage::Model);
    nv_ = state_.getNU();
    const int nb = floating_ ? 6 : 0;
    if (nv_ != nb + static_cast<int>(spec.joints.size()))
      throw std::runtime_error("simbody: nu " + std::to_string(nv_) + " differs from the spec");
    qidx_.assign(spec.joints.size(), -1);
    uidx_.assign(spec.joints.size(), -1);
    for (std::size_t k = 1; k < tree.size(); ++k) {
      int j = -1;
      for (std::size_t i = 0; i < spec.joints.size(); ++i)
        if (spec.joints[i] == tree[k].joint) j = static_cast<int>(i);
      if (j < 0) throw std::runtime_error("simbody: joint '" + tree[k].joint + "' not in the spec");
      const SimTK::MobilizedBody& mb = matter_.getMobilizedBody(index_[k]);
      qidx_[j] = mb.getFirstQIndex(state_);
      uidx_[j] = mb.getFirstUIndex(state_);
    }
    for (std::size_t j = 0; j < spec.joints.size(); ++j)
      if (qidx_[j] < 0) throw std::runtime_error("simbody: spec joint '" + spec.joints[j] + "' missing");
    if (floating_) root_u_ = matter_.getMobilizedBody(index_[0]).getFirstUIndex(state_);
    fmob_.resize(nv_);
    fbody_.resize(matter_.getNumBodies());
    udot_.resize(nv_);
    res_.resize(nv_);
  }
  std::string name() const override { return "simbody"; }
  unsigned capabilities() const override { return kAll; }
  std::string integrator() const override { return "semi-explicit Euler (SemiExplicitEulerIntegrator, fixed step)"; }

  void setState(const CanonicalState& s) override {
    SimTK::Vector& q = state_.updQ();
    SimTK::Vector& u = state_.updU();
    for (std::size_t j = 0; j < qidx_.size(); ++j) {
      q[qidx_[j]] = s.qj[j];
      u[uidx_[j]] = s.vj[j];
    }
    if (floating_) {
      const SimTK::MobilizedBody& root = matter_.getMobilizedBody(index_[0]);
      const Quat Q = s.base_quat.normalized();
      root.setQToFitTransform(state_, SimTK::Transform(SimTK::Rotation(sm(Q.toRotationMatrix()), true), sv(s.base_pos)));
      root.setUToFitVelocity(state_, SimTK::SpatialVec(sv(s.base_ang_vel), sv(s.base_lin_vel)));
    }
    system_.realize(state_, SimTK::Stage::Velocity);
    fresh_ = true;
  }
  void forwardDynamics(const VecX& tau, VecX& nudot) override {
    toU(tau, fmob_);
    if (floating_)
      for (int k = 0; k < 6; ++k) fmob_[root_u_ + k] = 0.0;
    // The articulated-body inertias calcAcceleration uses are Dynamics-stage.
    system_.realize(state_, SimTK::Stage::Dynamics);
    gravityForces();
    matter_.calcAccelerationIgnoringConstraints(state_, fmob_, fbody_, udot_, A_GB_);
    fromU(udot_, nudot);
  }
  void inverseDynamics(const VecX& nudot, VecX& tau) override {
    toU(nudot, udot_);
    gravityForces();
    fmob_ = 0.0;
    matter_.calcResidualForceIgnoringConstraints(state_, fmob_, fbody_, udot_, res_);
    fromU(res_, tau);
  }
  void massMatrix(MatX& M) override {
    matter_.calcM(state_, Ms_);
    M.resize(nv_, nv_);
    for (int i = 0; i < nv_; ++i)
      for (int j = 0; j < nv_; ++j) M(canon_[i], canon_[j]) = Ms_(i, j);
  }
  Vec3 com() override { return ev(matter_.calcSystemMassCenterLocationInGround(state_)); }
  Vec3 comVelocity() override { return ev(matter_.calcSystemMassCenterVelocityInGround(state_)); }
  Vec3 linearMomentum() override { return ev(matter_.calcSystemCentralMomentum(state_)[1]); }
  Vec3 angularMomentum() override { return ev(matter_.calcSystemCentralMomentum(state_)[0]); }

  void step(double dt) override {
    if (!integ_ || dt != dt_) {
      integ_ = std::make_unique<SimTK::SemiExplicitEulerIntegrator>(system_, dt);
      integ_->setAllowInterpolation(false);
      dt_ = dt;
      fresh_ = true;
    }
    if (fresh_) {
      state_.setTime(0.0);
      integ_->initialize(state_);
      fresh_ = false;
    }
    integ_->stepBy(dt);
    state_ = integ_->getState();
  }
  CanonicalState state() override {
    CanonicalState s;
    const SimTK::Vector& q = state_.getQ();
    const SimTK::Vector& u = state_.getU();
    s.qj.resize(qidx_.size());
    s.vj.resize(qidx_.size());
    for (std::size_t j = 0; j < qidx_.size(); ++j) {
      s.qj[j] = q[qidx_[j]];
      s.vj[j] = u[uidx_[j]];
    }
    if (floating_) {
      system_.realize(state_, SimTK::Stage::Velocity);
      const SimTK::MobilizedBody& root = matter_.getMobilizedBody(index_[0]);
      const SimTK::Transform& X = root.getBodyTransform(state_);
      const SimTK::Quaternion Q = X.R().convertRotationToQuaternion();
      s.base_quat = Quat(Q[0], Q[1], Q[2], Q[3]).normalized();
      s.base_pos = ev(X.p());
      const SimTK::SpatialVec& V = root.getBodyVelocity(state_);
      s.base_ang_vel = ev(V[0]);
      s.base_lin_vel = ev(V[1]);
    }
    return s;
  }

 private:
  void gravityForces() {
    fbody_ = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
    for (std::size_t b = 0; b < index_.size(); ++b) {
      const SimTK::MobilizedBody& mb = matter_.getMobilizedBody(index_[b]);
      const Vec3 f = mass_[b] * g_;
      const Vec3 r = ev(mb.getBodyRotation(state_) * sv(com_[b]));  // body origin -> CoM, Ground axes
      fbody_[index_[b]] = SimTK::SpatialVec(sv(r.cross(f)), sv(f));
    }
  }
  void buildCanon() {
    canon_.assign(nv_, -1);
    const int b = floating_ ? 6 : 0;
    for (std::size_t j = 0; j < uidx_.size(); ++j) canon_[uidx_[j]] = b + static_cast<int>(j);
    if (floating_)
      for (int k = 0; k < 6; ++k) canon_[root_u_ + k] = k;
  }
  void toU(const VecX& x, SimTK::Vector& out) {
    if (canon_.empty()) buildCanon();
    out.resize(nv_);
    for (int i = 0; i < nv_; ++i) out[i] = x[canon_[i]];
  }
  void fromU(const SimTK::Vector& in, VecX& x) {
    if (canon_.empty()) buildCanon();
    x.resize(nv_);
    for (int i = 0; i < nv_; ++i) x[canon_[i]] = in[i];
  }

 public:
  void prepare() { buildCanon(); }

 private:
  bool floating_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::Force::Gravity gravity_;
  Vec3 g_;
  SimTK::State state_;
  std::vector<double> mass_;
  std::vector<Vec3> com_;
  std::vector<SimTK::MobilizedBodyIndex> index_;
  std::vector<int> qidx_, uidx_, canon_;
  int root_u_ = 0;
  SimTK::Vector fmob_, udot_, res_;
  SimTK::Vector_<SimTK::SpatialVec> fbody_, A_GB_;
  SimTK::Matrix Ms_;
  std::unique_ptr<SimTK::SemiExplicitEulerIntegrator> integ_;
  double dt_ = 0.0;
  bool fresh_ = true;
};

}  // namespace

std::unique_ptr<Peer> makeSimbodyPeer(const PeerSpec& spec) {
  auto p = std::make_unique<SimbodyPeer>(spec);
  p->prepare();
  return p;
}

}  // namespace fulcrum::peers
