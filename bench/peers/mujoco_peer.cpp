// MuJoCo 2.2.2 adapter. Loading, neutralising and the exact-inertia write-back
// are mujoco_adapter.{h,cpp} (shared with the oracle test, docs/oracle.md).
//
// "mujoco-fused" is the same with MuJoCo's default fusestatic="true" (bodies
// on fixed joints welded into their parent, as Fulcrum does) and MuJoCo's own
// diagonalisation of the inertias (no exact write-back: ~1e-8 relative in M,
// docs/oracle.md). It is there for speed: fewer bodies per pass.
//
// Conventions: free joint qpos = [p, quat wxyz] (as canonical), qvel = [pdot
// (world), w_B (root axes)], qacc = d/dt qvel. With R the root orientation,
// qvel = P nu where P maps [w; pdot] -> [pdot; R^T w]; since
// d/dt (R^T w) = R^T wdot (w x w = 0), also qacc = P nudot, and forces map by
// duality f_mj = P f (P is orthogonal), M = P^T M_mj P.
#include <stdexcept>
#include <vector>

#include "bench/peers/mujoco_adapter.h"
#include "bench/peers/peer.h"
#include "bench/peers/peer_factories.h"

namespace fulcrum::peers {
namespace {

class MujocoPeer final : public Peer {
 public:
  MujocoPeer(const PeerSpec& spec, bool fused) : floating_(spec.floating), fused_(fused) {
    std::string err;
    mj_ = oracle::MujocoModel::loadUrdf(spec.urdf, spec.floating, &err, fused);
    if (!mj_) throw std::runtime_error(err);
    mj_->neutralize();
    // The exact inertias are written per link; a fused body has no single link.
    if (!fused) mj_->writeExactInertias(spec.urdf);
    mjModel* m = mj_->m;
    for (int k = 0; k < 3; ++k) m->opt.gravity[k] = spec.gravity[k];
    nv_ = m->nv;
    const int nb = spec.floating ? 6 : 0;
    if (nv_ != nb + static_cast<int>(spec.joints.size()))
      throw std::runtime_error("mujoco: nv " + std::to_string(nv_) + " differs from the spec");
    qadr_.resize(spec.joints.size());
    vadr_.resize(spec.joints.size());
    for (std::size_t j = 0; j < spec.joints.size(); ++j) {
      const int id = mj_name2id(m, mjOBJ_JOINT, spec.joints[j].c_str());
      if (id < 0) throw std::runtime_error("mujoco: no joint '" + spec.joints[j] + "'");
      qadr_[j] = m->jnt_qposadr[id];
      vadr_[j] = m->jnt_dofadr[id];
    }
    if (floating_) {
      const int id = mj_name2id(m, mjOBJ_JOINT, mj_->free_joint_name.c_str());
      if (id < 0 || m->jnt_type[id] != mjJNT_FREE) throw std::runtime_error("mujoco: no free joint");
      fq_ = m->jnt_qposadr[id];
      fv_ = m->jnt_dofadr[id];
    }
    dense_.resize(static_cast<std::size_t>(nv_) * nv_);
    canon_.assign(nv_, -1);  // canonical index of each MuJoCo dof
    for (std::size_t j = 0; j < vadr_.size(); ++j) canon_[vadr_[j]] = (floating_ ? 6 : 0) + static_cast<int>(j);
    if (floating_)
      for (int k = 0; k < 3; ++k) {
        canon_[fv_ + k] = 3 + k;  // linear (world) -> pdot
        canon_[fv_ + 3 + k] = k;  // angular (root axes) -> w, rotated below
      }
    mass_ = 0.0;
    for (int b = 0; b < m->nbody; ++b) mass_ += m->body_mass[b];
  }
  std::string name() const override { return fused_ ? "mujoco-fused" : "mujoco"; }
  unsigned capabilities() const override { return kAll; }
  std::string integrator() const override {
    return mj_->m->opt.integrator == mjINT_RK4 ? "RK4 (mj_step, mjINT_RK4)" : "semi-implicit Euler (mj_step, mjINT_EULER)";
  }
  bool setRK4(bool on) override {
    mj_->m->opt.integrator = on ? mjINT_RK4 : mjINT_EULER;
    return true;
  }

  void setState(const CanonicalState& s) override {
    mjData* d = mj_->d;
    for (std::size_t j = 0; j < qadr_.size(); ++j) {
      d->qpos[qadr_[j]] = s.qj[j];
      d->qvel[vadr_[j]] = s.vj[j];
    }
    if (floating_) {
      const Quat Q = s.base_quat.normalized();
      R_ = Q.toRotationMatrix();
      for (int k = 0; k < 3; ++k) d->qpos[fq_ + k] = s.base_pos[k];
      d->qpos[fq_ + 3] = Q.w(); d->qpos[fq_ + 4] = Q.x(); d->qpos[fq_ + 5] = Q.y(); d->qpos[fq_ + 6] = Q.z();
      const Vec3 wb = R_.transpose() * s.base_ang_vel;
      for (int k = 0; k < 3; ++k) {
        d->qvel[fv_ + k] = s.base_lin_vel[k];
        d->qvel[fv_ + 3 + k] = wb[k];
      }
    }
    for (int i = 0; i < 6 * mj_->m->nbody; ++i) d->xfrc_applied[i] = 0.0;
  }

  void forwardDynamics(const VecX& tau, VecX& nudot) override {
    mjData* d = mj_->d;
    toMj(tau, d->qfrc_applied);
    mj_forward(mj_->m, d);
    fromMj(d->qacc, nudot);
  }
  void inverseDynamics(const VecX& nudot, VecX& tau) override {
    mjData* d = mj_->d;
    for (int k = 0; k < nv_; ++k) d->qfrc_applied[k] = 0.0;
    toMj(nudot, d->qacc);
    mj_inverse(mj_->m, d);
    fromMj(d->qfrc_inverse, tau);
  }
  void massMatrix(MatX& M) override {
    mjData* d = mj_->d;
    mj_kinematics(mj_->m, d);
    mj_comPos(mj_->m, d);
    mj_crb(mj_->m, d);
    mj_fullM(mj_->m, dense_.data(), d->qM);
    // M = P' M_mj P: reorder by name, then rotate the base angular rows and
    // columns (MuJoCo's are in root axes, canonical ones in world axes).
    M.resize(nv_, nv_);
    for (int i = 0; i < nv_; ++i)
      for (int j = 0; j < nv_; ++j) M(canon_[i], canon_[j]) = dense_[static_cast<std::size_t>(i) * nv_ + j];
    if (floating_) {
      M.topRows<3>() = (R_ * M.topRows<3>()).eval();
      M.leftCols<3>() = (M.leftCols<3>() * R_.transpose()).eval();
    }
  }
  Vec3 com() override {
    subtree();
    return Vec3(mj_->d->subtree_com[0], mj_->d->subtree_com[1], mj_->d->subtree_com[2]);
  }
  Vec3 comVelocity() override {
    subtree();
    return Vec3(mj_->d->subtree_linvel[0], mj_->d->subtree_linvel[1], mj_->d->subtree_linvel[2]);
  }
  Vec3 linearMomentum() override { return mass_ * comVelocity(); }
  Vec3 angularMomentum() override {
    subtree();
    return Vec3(mj_->d->subtree_angmom[0], mj_->d->subtree_angmom[1], mj_->d->subtree_angmom[2]);
  }
  void step(double dt) override {
    mj_->m->opt.timestep = dt;
    for (int k = 0; k < nv_; ++k) mj_->d->qfrc_applied[k] = 0.0;
    mj_step(mj_->m, mj_->d);
  }
  CanonicalState state() override {
    const mjData* d = mj_->d;
    CanonicalState s;
    s.qj.resize(qadr_.size());
    s.vj.resize(qadr_.size());
    for (std::size_t j = 0; j < qadr_.size(); ++j) {
      s.qj[j] = d->qpos[qadr_[j]];
      s.vj[j] = d->qvel[vadr_[j]];
    }
    if (floating_) {
      s.base_pos = Vec3(d->qpos[fq_], d->qpos[fq_ + 1], d->qpos[fq_ + 2]);
      s.base_quat = Quat(d->qpos[fq_ + 3], d->qpos[fq_ + 4], d->qpos[fq_ + 5], d->qpos[fq_ + 6]).normalized();
      R_ = s.base_quat.toRotationMatrix();
      s.base_lin_vel = Vec3(d->qvel[fv_], d->qvel[fv_ + 1], d->qvel[fv_ + 2]);
      s.base_ang_vel = R_ * Vec3(d->qvel[fv_ + 3], d->qvel[fv_ + 4], d->qvel[fv_ + 5]);
    }
    return s;
  }

 private:
  void subtree() {
    mj_forward(mj_->m, mj_->d);  // positions, velocities (qfrc_applied as last set)
    mj_subtreeVel(mj_->m, mj_->d);
  }
  // canonical generalized vector (velocity, acceleration or force) -> MuJoCo dof order
  void toMj(const VecX& x, mjtNum* out) const {
    const int b = floating_ ? 6 : 0;
    for (std::size_t j = 0; j < vadr_.size(); ++j) out[vadr_[j]] = x[b + j];
    if (floating_) {
      const Vec3 ang = R_.transpose() * x.segment<3>(0);
      for (int k = 0; k < 3; ++k) {
        out[fv_ + k] = x[3 + k];
        out[fv_ + 3 + k] = ang[k];
      }
    }
  }
  void fromMj(const mjtNum* in, VecX& x) const {
    const int b = floating_ ? 6 : 0;
    x.resize(nv_);
    for (std::size_t j = 0; j < vadr_.size(); ++j) x[b + j] = in[vadr_[j]];
    if (floating_) {
      const Vec3 ang(in[fv_ + 3], in[fv_ + 4], in[fv_ + 5]);
      x.segment<3>(0) = R_ * ang;
      for (int k = 0; k < 3; ++k) x[3 + k] = in[fv_ + k];
    }
  }
  bool floating_, fused_;
  std::unique_ptr<oracle::MujocoModel> mj_;
  std::vector<int> qadr_, vadr_;
  int fq_ = -1, fv_ = -1;
  Mat3 R_ = Mat3::Identity();
  std::vector<mjtNum> dense_;
  std::vector<int> canon_;
  double mass_ = 0.0;
};

}  // namespace

std::unique_ptr<Peer> makeMujocoPeer(const PeerSpec& spec) { return std::make_unique<MujocoPeer>(spec, false); }
std::unique_ptr<Peer> makeMujocoFusedPeer(const PeerSpec& spec) { return std::make_unique<MujocoPeer>(spec, true); }

}  // namespace fulcrum::peers
