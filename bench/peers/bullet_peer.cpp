// Bullet 3.24 adapter: btMultiBody in double precision (bullet-float64),
// built from urdfdom (urdf_tree.h: fixed joints welded, so every Bullet link
// is one movable body and none is massless).
//
// Bullet's link and base frames sit at the centre of mass with principal axes
// (diagonal inertia). Per body: the CoM c and the principal basis P (Eigen's
// self-adjoint solver, det +1) of the welded inertia; for a link hanging from
// body p through the joint frame X (in p's frame):
//   rotParentToThis           = P' X.R' P_p   (parent CoM axes -> this CoM axes)
//   parentComToThisPivotOffset = P_p' (X.p - c_p)
//   thisPivotToThisComOffset   = P' c
//   joint axis                 = P' axis.
// Default damping (0.04 linear and angular) is zeroed; the gyroscopic term
// stays on; the coordinate-velocity clamp is lifted. Gravity is not applied by
// btMultiBody itself (the dynamics world does it): the adapter adds m g at
// every CoM before each call.
//
// Conventions: base position = world CoM of the root body, orientation = the
// world-to-base quaternion of the CoM frame (R P_0)', base velocity = world
// velocity of that CoM, base omega = world angular velocity. With r = R c_0:
//   v_com = pdot + w x r,   pddot = a_com - wdot x r - w x (w x r).
// computeAccelerationsArticulatedBodyAlgorithmMultiDof returns [wdot (world),
// a_com (world), joint accelerations]. btMultiBody has no inverse dynamics or
// mass matrix (Bullet's separate InverseDynamics library ships no headers in
// Debian), so those two throw.
#include <memory>
#include <stdexcept>
#include <vector>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLink.h>
#include <Eigen/Eigenvalues>

#include "bench/peers/peer.h"
#include "bench/peers/peer_factories.h"
#include "bench/peers/urdf_tree.h"

#ifndef BT_USE_DOUBLE_PRECISION
#error "the Bullet peer needs double precision (pkg-config bullet-float64)"
#endif

namespace fulcrum::peers {
namespace {

btVector3 bv(const Vec3& x) { return btVector3(x.x(), x.y(), x.z()); }
Vec3 ev(const btVector3& x) { return Vec3(x.x(), x.y(), x.z()); }
btQuaternion bq(const Mat3& R) {
  const Quat q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}
Mat3 em(const btQuaternion& q) { return Quat(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix(); }

void principal(const Mat3& Ic, Mat3& P, Vec3& lam) {
  if (Ic(0, 1) == 0.0 && Ic(0, 2) == 0.0 && Ic(1, 2) == 0.0) {
    P.setIdentity();
    lam = Ic.diagonal();
    return;
  }
  Eigen::SelfAdjointEigenSolver<Mat3> es(Ic);
  P = es.eigenvectors();
  if (P.determinant() < 0.0) P.col(2) = -P.col(2);
  lam = es.eigenvalues();
}

class BulletPeer final : public Peer {
 public:
  explicit BulletPeer(const PeerSpec& spec) : floating_(spec.floating), g_(spec.gravity) {
    const std::vector<UrdfBody> tree = readUrdfTree(spec.urdf);
    const int n = static_cast<int>(tree.size());
    P_.resize(n);
    c_.resize(n);
    lam_.resize(n);
    mass_.resize(n);
    for (int b = 0; b < n; ++b) {
      principal(tree[b].Ic, P_[b], lam_[b]);
      c_[b] = tree[b].com;
      mass_[b] = tree[b].mass;
    }
    mb_ = std::make_unique<btMultiBody>(n - 1, mass_[0], bv(lam_[0]), !floating_, false);
    for (int b = 1; b < n; ++b) {
      const UrdfBody& B = tree[b];
      const int p = B.parent;
      const Transform& X = B.X_parent_joint;
      const Mat3 R = P_[b].transpose() * X.R.transpose() * P_[p];
      const btVector3 e = bv(P_[p].transpose() * (X.p - c_[p]));
      const btVector3 d = bv(P_[b].transpose() * c_[b]);
      const btVector3 axis = bv(P_[b].transpose() * B.axis);
      if (B.type == UrdfBody::Joint::Revolute)
        mb_->setupRevolute(b - 1, mass_[b], bv(lam_[b]), p - 1, bq(R), axis, e, d, true);
      else
        mb_->setupPrismatic(b - 1, mass_[b], bv(lam_[b]), p - 1, bq(R), axis, e, d, true);
    }
    mb_->finalizeMultiDof();
    mb_->setLinearDamping(0.0);
    mb_->setAngularDamping(0.0);
    mb_->setUseGyroTerm(true);
    mb_->setMaxCoordinateVelocity(1e30);
    mb_->setCanSleep(false);
    mb_->setHasSelfCollision(false);

    nv_ = (floating_ ? 6 : 0) + (n - 1);
    if (nv_ != (floating_ ? 6 : 0) + static_cast<int>(spec.joints.size()))
      throw std::runtime_error("bullet: dof count differs from the spec");
    link_.assign(spec.joints.size(), -1);
    for (int b = 1; b < n; ++b)
      for (std::size_t j = 0; j < spec.joints.size(); ++j)
        if (spec.joints[j] == tree[b].joint) link_[j] = b - 1;
    for (std::size_t j = 0; j < spec.joints.size(); ++j)
      if (link_[j] < 0) throw std::runtime_error("bullet: no joint '" + spec.joints[j] + "'");
    omega_.resize(n);
    vel_.resize(n);
    w2l_.resize(n);
    org_.resize(n);
    if (!floating_) {  // the root body is the world frame
      mb_->setBasePos(bv(c_[0]));
      mb_->setWorldToBaseRot(bq(P_[0].transpose()));
    }
  }
  std::string name() const override { return "bullet"; }
  unsigned capabilities() const override { return kFD | kCoM | kCoMVel | kLinMom | kAngMom | kStep; }
  std::string integrator() const override { return "semi-implicit Euler (ABA velocity update, stepPositionsMultiDof)"; }

  void setState(const CanonicalState& s) override {
    for (std::size_t j = 0; j < link_.size(); ++j) {
      mb_->setJointPos(link_[j], s.qj[j]);
      mb_->setJointVel(link_[j], s.vj[j]);
    }
    if (floating_) {
      R_ = s.base_quat.normalized().toRotationMatrix();
      w_ = s.base_ang_vel;
      r_ = R_ * c_[0];
      mb_->setBasePos(bv(s.base_pos + r_));
      mb_->setWorldToBaseRot(bq((R_ * P_[0]).transpose()));
      mb_->setBaseOmega(bv(w_));
      mb_->setBaseVel(bv(s.base_lin_vel + w_.cross(r_)));
    }
  }
  void forwardDynamics(const VecX& tau, VecX& nudot) override {
    const int b = floating_ ? 6 : 0;
    applyForces(&tau, b);
    mb_->computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, r_scratch_, v_scratch_, m_scratch_, false,
                                                              false, false);
    const btScalar* out = &r_scratch_[mb_->getNumDofs()];
    nudot.resize(nv_);
    for (std::size_t j = 0; j < link_.size(); ++j) nudot[b + j] = out[6 + link_[j]];
    if (floating_) {
      const Vec3 wd(out[0], out[1], out[2]), ac(out[3], out[4], out[5]);
      nudot.segment<3>(0) = wd;
      nudot.segment<3>(3) = ac - wd.cross(r_) - w_.cross(w_.cross(r_));
    }
  }
  void inverseDynamics(const VecX&, VecX&) override {
    throw std::runtime_error("bullet: btMultiBody offers no inverse dynamics");
  }
  void massMatrix(MatX&) override { throw std::runtime_error("bullet: btMultiBody offers no mass matrix"); }
  Vec3 com() override {
    kinematics();
    return G_;
  }
  Vec3 comVelocity() override {
    kinematics();
    return vG_;
  }
  Vec3 linearMomentum() override {
    kinematics();
    return M_ * vG_;
  }
  Vec3 angularMomentum() override {
    kinematics();
    return L_;
  }
  void step(double dt) override {
    applyForces(nullptr, 0);
    mb_->computeAccelerationsArticulatedBodyAlgorithmMultiDof(dt, r_scratch_, v_scratch_, m_scratch_, false, false,
                                                              false);
    mb_->stepPositionsMultiDof(dt);
  }
  CanonicalState state() override {
    CanonicalState s;
    s.qj.resize(link_.size());
    s.vj.resize(link_.size());
    for (std::size_t j = 0; j < link_.size(); ++j) {
      s.qj[j] = mb_->getJointPos(link_[j]);
      s.vj[j] = mb_->getJointVel(link_[j]);
    }
    if (floating_) {
      const Mat3 RC = em(mb_->getWorldToBaseRot()).transpose();  // CoM frame -> world
      R_ = RC * P_[0].transpose();
      s.base_quat = Quat(R_).normalized();
      R_ = s.base_quat.toRotationMatrix();
      r_ = R_ * c_[0];
      w_ = ev(mb_->getBaseOmega());
      s.base_pos = ev(mb_->getBasePos()) - r_;
      s.base_ang_vel = w_;
      s.base_lin_vel = ev(mb_->getBaseVel()) - w_.cross(r_);
    }
    return s;
  }

 private:
  void applyForces(const VecX* tau, int b) {
    mb_->clearForcesAndTorques();
    mb_->addBaseForce(bv(mass_[0] * g_));
    for (int i = 0; i < mb_->getNumLinks(); ++i) mb_->addLinkForce(i, bv(mass_[i + 1] * g_));
    if (tau)
      for (std::size_t j = 0; j < link_.size(); ++j) mb_->addJointTorque(link_[j], (*tau)[b + j]);
  }
  // World CoM positions and velocities of every body from Bullet's own
  // forward kinematics and tree velocities (link frames).
  void kinematics() {
    mb_->forwardKinematics(w2l_, org_);
    mb_->compTreeLinkVelocities(omega_.data(), vel_.data());
    const int n = mb_->getNumLinks() + 1;
    M_ = 0.0;
    Vec3 mx = Vec3::Zero(), mv = Vec3::Zero();
    std::vector<Mat3>& Rw = Rw_;
    Rw.resize(n);
    std::vector<Vec3>& x = x_;
    x.resize(n);
    for (int i = 0; i < n; ++i) {
      Rw[i] = em(w2l_[i]).transpose();  // COM frame -> world
      x[i] = ev(org_[i]);
      const Vec3 v = Rw[i] * ev(vel_[i]);
      M_ += mass_[i];
      mx += mass_[i] * x[i];
      mv += mass_[i] * v;
    }
    G_ = mx / M_;
    vG_ = mv / M_;
    L_.setZero();
    for (int i = 0; i < n; ++i) {
      const Vec3 w = Rw[i] * ev(omega_[i]);
      const Vec3 v = Rw[i] * ev(vel_[i]);
      L_ += Rw[i] * lam_[i].asDiagonal() * Rw[i].transpose() * w + mass_[i] * (x[i] - G_).cross(v);
    }
  }

  bool floating_;
  Vec3 g_;
  std::unique_ptr<btMultiBody> mb_;
  std::vector<Mat3> P_;
  std::vector<Vec3> c_, lam_;
  std::vector<double> mass_;
  std::vector<int> link_;
  Mat3 R_ = Mat3::Identity();
  Vec3 w_ = Vec3::Zero(), r_ = Vec3::Zero();
  btAlignedObjectArray<btScalar> r_scratch_;
  btAlignedObjectArray<btVector3> v_scratch_;
  btAlignedObjectArray<btMatrix3x3> m_scratch_;
  btAlignedObjectArray<btQuaternion> w2l_;
  btAlignedObjectArray<btVector3> org_;
  std::vector<btVector3> omega_, vel_;
  std::vector<Mat3> Rw_;
  std::vector<Vec3> x_;
  double M_ = 0.0;
  Vec3 G_ = Vec3::Zero(), vG_ = Vec3::Zero(), L_ = Vec3::Zero();
};

}  // namespace

std::unique_ptr<Peer> makeBulletPeer(const PeerSpec& spec) { return std::make_unique<BulletPeer>(spec); }

}  // namespace fulcrum::peers
