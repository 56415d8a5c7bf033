// KDL 1.5 adapter: fixed-base inverse dynamics only (KDL::TreeIdSolver_RNE on
// the tree kdl_parser builds from the URDF). KDL has no floating base and no
// tree forward dynamics or tree mass matrix, so every other call throws.
//
// Conventions: joints are matched by name to KDL's q numbering
// (TreeElement q_nr); gravity is KDL's gravity vector in the root frame (the
// root link is the world). Fixed joints are segments with Joint::None; the
// root link's own inertia is ignored by KDL, which is harmless for a fixed
// base's inverse dynamics.
#include <memory>
#include <stdexcept>
#include <vector>

#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "bench/peers/peer.h"
#include "bench/peers/peer_factories.h"

namespace fulcrum::peers {
namespace {

class KdlPeer final : public Peer {
 public:
  explicit KdlPeer(const PeerSpec& spec) {
    if (spec.floating) throw std::runtime_error("kdl: fixed base only");
    const std::string tmp = writeTempFile(stripUrdf(readTextFile(spec.urdf)), ".urdf");
    const bool ok = kdl_parser::treeFromFile(tmp, tree_);
    std::remove(tmp.c_str());
    if (!ok) throw std::runtime_error("kdl_parser refused " + spec.urdf);
    nv_ = static_cast<int>(spec.joints.size());
    if (static_cast<int>(tree_.getNrOfJoints()) != nv_)
      throw std::runtime_error("kdl: " + std::to_string(tree_.getNrOfJoints()) + " joints, the spec has " +
                               std::to_string(nv_));
    idx_.assign(nv_, -1);
    for (const auto& kv : tree_.getSegments()) {
      const KDL::Segment& seg = GetTreeElementSegment(kv.second);
      if (seg.getJoint().getType() == KDL::Joint::None) continue;
      for (int j = 0; j < nv_; ++j)
        if (spec.joints[j] == seg.getJoint().getName()) idx_[j] = static_cast<int>(GetTreeElementQNr(kv.second));
    }
    for (int j = 0; j < nv_; ++j)
      if (idx_[j] < 0) throw std::runtime_error("kdl: no joint '" + spec.joints[j] + "'");
    solver_ = std::make_unique<KDL::TreeIdSolver_RNE>(tree_, KDL::Vector(spec.gravity.x(), spec.gravity.y(),
                                                                         spec.gravity.z()));
    q_ = KDL::JntArray(nv_);
    qd_ = KDL::JntArray(nv_);
    qdd_ = KDL::JntArray(nv_);
    tau_ = KDL::JntArray(nv_);
  }
  std::string name() const override { return "kdl"; }
  unsigned capabilities() const override { return kID; }
  std::string integrator() const override { return "none"; }

  void setState(const CanonicalState& s) override {
    for (int j = 0; j < nv_; ++j) {
      q_(idx_[j]) = s.qj[j];
      qd_(idx_[j]) = s.vj[j];
    }
  }
  void inverseDynamics(const VecX& nudot, VecX& tau) override {
    for (int j = 0; j < nv_; ++j) qdd_(idx_[j]) = nudot[j];
    const int rc = solver_->CartToJnt(q_, qd_, qdd_, fext_, tau_);
    if (rc < 0) throw std::runtime_error("kdl: TreeIdSolver_RNE failed (" + std::to_string(rc) + ")");
    tau.resize(nv_);
    for (int j = 0; j < nv_; ++j) tau[j] = tau_(idx_[j]);
  }
  void forwardDynamics(const VecX&, VecX&) override { unsupported("forward dynamics"); }
  void massMatrix(MatX&) override { unsupported("the mass matrix"); }
  Vec3 com() override { unsupported("the CoM"); }
  Vec3 comVelocity() override { unsupported("the CoM velocity"); }
  Vec3 linearMomentum() override { unsupported("momentum"); }
  Vec3 angularMomentum() override { unsupported("momentum"); }
  void step(double) override { unsupported("stepping"); }
  CanonicalState state() override { unsupported("stepping"); }

 private:
  [[noreturn]] static void unsupported(const char* what) {
    throw std::runtime_error(std::string("kdl: ") + what + " is not offered");
  }
  KDL::Tree tree_;
  std::unique_ptr<KDL::TreeIdSolver_RNE> solver_;
  std::vector<int> idx_;
  KDL::JntArray q_, qd_, qdd_, tau_;
  KDL::WrenchMap fext_;
};

}  // namespace

std::unique_ptr<Peer> makeKdlPeer(const PeerSpec& spec) { return std::make_unique<KdlPeer>(spec); }

}  // namespace fulcrum::peers
