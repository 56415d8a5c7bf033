// DART 6.12 adapter (its own URDF loader, dart::utils::DartLoader).
//
// Loading: the URDF without comments/visuals/collisions goes to a temporary
// file (DART wants an absolute URI); links without <inertial> get a zero
// default inertia (DART's default is 1 kg); the root joint is a FreeJoint
// (floating) or a WeldJoint (fixed). Fixed joints become WeldJoints: one DART
// body per link. After loading: every joint's damping, Coulomb friction,
// spring stiffness and limit enforcement are zeroed (DART 6.12 has no armature), and mimic
// joints (DartLoader makes them ActuatorType::MIMIC) are made independent
// FORCE joints, as in Fulcrum.
//
// Conventions: FreeJoint positions are [log(R), p] of the root link; its
// velocities are the root twist in ROOT coordinates [w_B; v_B] (origin
// velocity), and its accelerations d/dt [w_B; v_B], i.e. Fulcrum's. So with
// R the root orientation: w = R w_B, pdot = R v_B, wdot = R wdot_B,
// pddot = R (vdot_B + w_B x v_B); forces: [n; f] = [R n_B; R f_B].
#include <memory>
#include <stdexcept>
#include <vector>

#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/DegreeOfFreedom.hpp>
#include <dart/dynamics/FreeJoint.hpp>
#include <dart/dynamics/Joint.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/utils/urdf/DartLoader.hpp>

#include "bench/peers/peer.h"
#include "bench/peers/peer_factories.h"

#include <filesystem>

namespace fulcrum::peers {
namespace {

class DartPeer final : public Peer {
 public:
  explicit DartPeer(const PeerSpec& spec) : floating_(spec.floating) {
    const std::string tmp = writeTempFile(stripUrdf(readTextFile(spec.urdf)), ".urdf");
    dart::utils::DartLoader::Options opt(
        nullptr,
        spec.floating ? dart::utils::DartLoader::RootJointType::FLOATING
                      : dart::utils::DartLoader::RootJointType::FIXED,
        dart::dynamics::Inertia(0.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()));
    dart::utils::DartLoader loader(opt);
    skel_ = loader.parseSkeleton(dart::common::Uri::createFromPath(tmp));
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    if (!skel_) throw std::runtime_error("DartLoader refused " + spec.urdf);
    skel_->setGravity(Eigen::Vector3d(spec.gravity.x(), spec.gravity.y(), spec.gravity.z()));
    for (std::size_t j = 0; j < skel_->getNumJoints(); ++j) {
      dart::dynamics::Joint* J = skel_->getJoint(j);
      J->setActuatorType(dart::dynamics::Joint::FORCE);
      J->setLimitEnforcement(false);
      for (std::size_t k = 0; k < J->getNumDofs(); ++k) {
        J->setDampingCoefficient(k, 0.0);
        J->setCoulombFriction(k, 0.0);
        J->setSpringStiffness(k, 0.0);
      }
    }
    nv_ = static_cast<int>(skel_->getNumDofs());
    const int nb = floating_ ? 6 : 0;
    if (nv_ != nb + static_cast<int>(spec.joints.size()))
      throw std::runtime_error("dart: " + std::to_string(nv_) + " dofs, the spec has " +
                               std::to_string(nb + spec.joints.size()));
    idx_.resize(spec.joints.size());
    for (std::size_t j = 0; j < spec.joints.size(); ++j) {
      dart::dynamics::Joint* J = skel_->getJoint(spec.joints[j]);
      if (!J || J->getNumDofs() != 1) throw std::runtime_error("dart: no 1-dof joint '" + spec.joints[j] + "'");
      idx_[j] = static_cast<int>(J->getIndexInSkeleton(0));
    }
    if (floating_) {
      root_ = dynamic_cast<dart::dynamics::FreeJoint*>(skel_->getRootJoint());
      if (!root_) throw std::runtime_error("dart: the root joint is not a FreeJoint");
      r0_ = static_cast<int>(root_->getIndexInSkeleton(0));
    }
    canon_.assign(nv_, -1);  // canonical index of each DART dof
    for (std::size_t j = 0; j < idx_.size(); ++j) canon_[idx_[j]] = (floating_ ? 6 : 0) + static_cast<int>(j);
    if (floating_)
      for (int k = 0; k < 6; ++k) canon_[r0_ + k] = k;
    pos_ = Eigen::VectorXd::Zero(nv_);
    vel_ = Eigen::VectorXd::Zero(nv_);
    buf_ = Eigen::VectorXd::Zero(nv_);
  }
  std::string name() const override { return "dart"; }
  unsigned capabilities() const override { return kAll; }
  std::string integrator() const override { return "semi-implicit Euler (Skeleton integrateVelocities/Positions)"; }

  void setState(const CanonicalState& s) override {
    for (std::size_t j = 0; j < idx_.size(); ++j) {
      pos_[idx_[j]] = s.qj[j];
      vel_[idx_[j]] = s.vj[j];
    }
    if (floating_) {
      R_ = s.base_quat.normalized().toRotationMatrix();
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = R_;
      X.translation() = s.base_pos;
      pos_.segment<6>(r0_) = dart::dynamics::FreeJoint::convertToPositions(X);
      vel_.segment<3>(r0_) = R_.transpose() * s.base_ang_vel;
      vel_.segment<3>(r0_ + 3) = R_.transpose() * s.base_lin_vel;
    }
    skel_->setPositions(pos_);
    skel_->setVelocities(vel_);
  }
  void forwardDynamics(const VecX& tau, VecX& nudot) override {
    toDart(tau, buf_, /*accel=*/false);
    if (floating_) buf_.segment<6>(r0_).setZero();
    skel_->setForces(buf_);
    skel_->computeForwardDynamics();
    fromDart(skel_->getAccelerations(), nudot, /*accel=*/true);
  }
  void inverseDynamics(const VecX& nudot, VecX& tau) override {
    toDart(nudot, buf_, /*accel=*/true);
    skel_->setAccelerations(buf_);
    skel_->computeInverseDynamics(false, false, false);
    fromDart(skel_->getForces(), tau, /*accel=*/false);
  }
  void massMatrix(MatX& M) override {
    // M = P' M_dart P: reorder by name, rotate the base rows/columns (root -> world axes).
    const Eigen::MatrixXd& Md = skel_->getMassMatrix();
    M.resize(nv_, nv_);
    for (int i = 0; i < nv_; ++i)
      for (int j = 0; j < nv_; ++j) M(canon_[i], canon_[j]) = Md(i, j);
    if (floating_) {
      for (int k = 0; k < 2; ++k) {
        M.middleRows<3>(3 * k) = (R_ * M.middleRows<3>(3 * k)).eval();
        M.middleCols<3>(3 * k) = (M.middleCols<3>(3 * k) * R_.transpose()).eval();
      }
    }
  }
  Vec3 com() override { return skel_->getCOM(); }
  Vec3 comVelocity() override { return skel_->getCOMLinearVelocity(); }
  Vec3 linearMomentum() override { return skel_->getMass() * skel_->getCOMLinearVelocity(); }
  Vec3 angularMomentum() override {
    // Sum over the bodies of R Ic R' w + m (c - G) x cdot (DART's per-body
    // kinematics and inertias).
    const Vec3 G = skel_->getCOM();
    Vec3 L = Vec3::Zero();
    for (std::size_t b = 0; b < skel_->getNumBodyNodes(); ++b) {
      const dart::dynamics::BodyNode* B = skel_->getBodyNode(b);
      const Mat3 R = B->getWorldTransform().linear();
      const Mat3 Ic = B->getInertia().getMoment();
      const Vec3 w = B->getAngularVelocity();
      L += R * Ic * R.transpose() * w + B->getMass() * (B->getCOM() - G).cross(B->getCOMLinearVelocity());
    }
    return L;
  }
  void step(double dt) override {
    buf_.setZero();
    skel_->setForces(buf_);
    skel_->computeForwardDynamics();
    skel_->integrateVelocities(dt);
    skel_->integratePositions(dt);
  }
  CanonicalState state() override {
    CanonicalState s;
    const Eigen::VectorXd q = skel_->getPositions(), v = skel_->getVelocities();
    s.qj.resize(idx_.size());
    s.vj.resize(idx_.size());
    for (std::size_t j = 0; j < idx_.size(); ++j) {
      s.qj[j] = q[idx_[j]];
      s.vj[j] = v[idx_[j]];
    }
    if (floating_) {
      const Eigen::Isometry3d X = dart::dynamics::FreeJoint::convertToTransform(q.segment<6>(r0_));
      R_ = X.linear();
      s.base_pos = X.translation();
      s.base_quat = Quat(R_);
      s.base_ang_vel = R_ * v.segment<3>(r0_);
      s.base_lin_vel = R_ * v.segment<3>(r0_ + 3);
    }
    return s;
  }

 private:
  // canonical -> DART dof order (velocity-like: w_B = R' w, v_B = R' pdot;
  // acceleration: also minus w_B x v_B on the linear part; force: R' n, R' f).
  void toDart(const VecX& x, Eigen::VectorXd& out, bool accel) const {
    const int b = floating_ ? 6 : 0;
    for (std::size_t j = 0; j < idx_.size(); ++j) out[idx_[j]] = x[b + j];
    if (floating_) {
      out.segment<3>(r0_) = R_.transpose() * x.segment<3>(0);
      Vec3 lin = R_.transpose() * x.segment<3>(3);
      if (accel) lin -= vel_.segment<3>(r0_).cross(vel_.segment<3>(r0_ + 3));
      out.segment<3>(r0_ + 3) = lin;
    }
  }
  void fromDart(const Eigen::VectorXd& in, VecX& x, bool accel) const {
    const int b = floating_ ? 6 : 0;
    x.resize(nv_);
    for (std::size_t j = 0; j < idx_.size(); ++j) x[b + j] = in[idx_[j]];
    if (floating_) {
      x.segment<3>(0) = R_ * in.segment<3>(r0_);
      Vec3 lin = in.segment<3>(r0_ + 3);
      if (accel) lin += vel_.segment<3>(r0_).cross(vel_.segment<3>(r0_ + 3));
      x.segment<3>(3) = R_ * lin;
    }
  }
  bool floating_;
  dart::dynamics::SkeletonPtr skel_;
  dart::dynamics::FreeJoint* root_ = nullptr;
  int r0_ = 0;
  std::vector<int> idx_, canon_;
  Mat3 R_ = Mat3::Identity();
  Eigen::VectorXd pos_, vel_, buf_;
};

}  // namespace

std::unique_ptr<Peer> makeDartPeer(const PeerSpec& spec) { return std::make_unique<DartPeer>(spec); }

}  // namespace fulcrum::peers
