// Model: the immutable description of a rigid-body tree.
//
// Bodies are stored in topological order (parent[i] < i). Every body is the
// child of exactly one movable joint: revolute/continuous/prismatic (1 DoF) or,
// for body 0 of a floating-base model, a free-flyer (6 DoF). Links connected
// by fixed joints are welded into the body they hang from; they stay named
// frames. For a fixed base, the root link and everything welded to it belong
// to the world (body index -1).
//
// Configuration q (size nq) and velocity v (size nv):
//   fixed base:    q = [q_joints],                   v = [v_joints]
//   floating base: q = [p_WB (3), quat_WB (w,x,y,z), q_joints]
//                  v = [w_B (3), v_B (3), v_joints]
// where w_B, v_B are the root's angular velocity and the velocity of its
// origin, both in root-body coordinates. See docs/conventions.md.
#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "fulcrum/engine/spatial.h"

namespace fulcrum {

// The text with its control characters escaped (\n, \r, \t, \xNN): names
// and values quoted in an error message may hold them (an XML `&#10;`, a YAML
// escape, a NUL in a path), and every Fulcrum error is one line.
std::string escapeControlCharacters(const std::string& text);

// Thrown for any invalid model description. what() names the offending item
// (one line: control characters are escaped).
class ModelError : public std::runtime_error {
 public:
  explicit ModelError(const std::string& what) : std::runtime_error(escapeControlCharacters(what)) {}
};

enum class JointType : unsigned char { Fixed, Revolute, Continuous, Prismatic, Free };

const char* jointTypeName(JointType t);

// A double as text that reads back to the same value (17 significant digits), for messages.
std::string formatNumber(double x);

struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();
  double effort = std::numeric_limits<double>::infinity();
};

// A named frame rigidly attached to a body (or to the world, body = -1).
struct Frame {
  enum class Kind : unsigned char { Link, Extra };
  std::string name;
  int body = -1;       // body the frame is attached to, -1 = world
  Transform placement; // pose of the frame in the body frame
  Kind kind = Kind::Link;
};

class ModelBuilder;

// An array of the Model that only the Model and its builder can change (the
// arrays that derived data depend on): read it like a const std::vector.
template <class T>
class ModelArray {
 public:
  using value_type = T;
  using const_reference = typename std::vector<T>::const_reference;
  using const_iterator = typename std::vector<T>::const_iterator;
  using iterator = const_iterator;
  const_reference operator[](std::size_t i) const { return v_[i]; }
  std::size_t size() const { return v_.size(); }
  bool empty() const { return v_.empty(); }
  const_iterator begin() const { return v_.cbegin(); }
  const_iterator end() const { return v_.cend(); }
  const std::vector<T>& vector() const { return v_; }
  operator const std::vector<T>&() const { return v_; }
  friend bool operator==(const ModelArray& a, const std::vector<T>& b) { return a.v_ == b; }
  friend bool operator==(const ModelArray& a, const ModelArray& b) { return a.v_ == b.v_; }

 private:
  friend struct Model;
  friend class ModelBuilder;
  std::vector<T> v_;
};

// A Model is made by ModelBuilder (or the URDF loader). The tree, the joint
// axes and placements and the inertias are read-only arrays: the cached data
// derived from them (6x6 inertias, subtree masses, the total mass, the axis
// dispatch) stay consistent because only the setters below change them.
// Gravity, names, joint limits, armature, damping and frames have no derived
// data and are plain fields.
struct Model {
  std::string name;
  bool floating = false;

  int nb = 0;       // number of moving bodies
  int nq = 0;       // configuration size
  int nv = 0;       // velocity size
  int njoints = 0;  // named movable joints (free-flyer excluded)

  // --- per body [nb] -------------------------------------------------------
  ModelArray<int> parent;           // parent body, -1 = world
  ModelArray<JointType> jtype;      // joint connecting the body to its parent
  ModelArray<Transform> Xtree;      // joint frame in the parent body frame
  ModelArray<Vec3> axis;            // unit joint axis, body coordinates
  ModelArray<Inertia> inertia;      // body inertia incl. welded links, body frame
  ModelArray<int> q_idx;            // first index in q
  ModelArray<int> v_idx;            // first index in v
  ModelArray<int> subtree_end;      // bodies i..subtree_end[i]-1 form i's subtree
  std::vector<std::string> body_names;  // name of the link that defines the body
  // Derived, for fast joint dispatch: axis is +-e_k (axis_index k in 0..2, sign
  // axis_sign) or general (axis_index -1); Xtree[i].R is exactly identity.
  ModelArray<int> axis_index;
  ModelArray<double> axis_sign;
  ModelArray<bool> xtree_rot_identity;
  ModelArray<double> subtree_mass;  // mass of body i and its descendants
  ModelArray<Mat6> inertia_matrix;  // inertia[i] as a 6x6 matrix (body frame)
  ModelArray<SpatialInertia> inertia_compact;  // inertia[i] about the body origin, compact (body frame)

  // --- per named joint [njoints], engine order (= v order after the base) --
  std::vector<std::string> joint_names;
  std::vector<JointType> joint_types;   // Revolute, Continuous or Prismatic
  std::vector<JointLimits> limits;
  ModelArray<int> joint_body;           // body moved by the joint

  // --- per velocity index [nv] ---------------------------------------------
  std::vector<double> armature;     // reflected rotor inertia, added to M's diagonal
  std::vector<double> damping;      // viscous damping: tau_damping = -damping * v
  ModelArray<int> dof_parent;       // parent dof in the tree (-1 for none): for LTDL

  // --- frames: every link, then extra frames --------------------------------
  std::vector<Frame> frames;

  Vec3 gravity = Vec3(0.0, 0.0, -9.81);

  // Mass welded to the world (root link of a fixed-base model), world frame.
  // Counted in mass, CoM and potential energy; it never moves.
  const Inertia& worldInertia() const { return world_inertia_; }
  // Mass of every body plus the world-welded mass.
  double totalMass() const { return total_mass_; }

  // The only ways to change what derived data depend on; each checks its
  // input, throws ModelError naming the body and recomputes the derived data.
  // A physical inertia (ModelBuilder::validateInertia, strict) for body b.
  void setBodyInertia(int body, const Inertia& I);
  // The joint frame of body b in its parent's frame (a rotation and a finite translation).
  void setJointPlacement(int body, const Transform& X);
  // The joint axis of body b (1-DoF joints; normalised, non-zero, finite).
  void setJointAxis(int body, const Vec3& axis);
  // The lumped inertia of the world-welded links (world frame; mass may be 0),
  // e.g. to move a fixed-base robot's welded base with its root placement.
  void setWorldInertia(const Inertia& I);

  // Lookups: -1 when absent.
  int jointIndex(const std::string& joint_name) const;
  int frameIndex(const std::string& frame_name) const;
  int bodyIndex(const std::string& link_name) const;
  // Throwing variants: ModelError naming the missing item.
  int jointIndexOrThrow(const std::string& joint_name) const;
  int frameIndexOrThrow(const std::string& frame_name) const;

  int jointQ(int j) const { return q_idx[joint_body[j]]; }
  int jointV(int j) const { return v_idx[joint_body[j]]; }

  // The name of configuration entry k (velocity = false) or velocity entry k,
  // as messages spell it: "base position x", "base quaternion w",
  // "base angular velocity x", "joint 'knee'"; "index k" past the joints.
  std::string coordinateName(int k, bool velocity) const;
  // Its log signal name (docs/logs.md): "q.base.x", "q.base.qw", "v.base.wx", "q.knee", "v.7".
  std::string coordinateSignal(int k, bool velocity) const;

  // Neutral configuration: zero joints, identity base orientation.
  VecX neutral() const;

 private:
  friend class ModelBuilder;
  void updateDerived();      // axis dispatch, 6x6 inertias, subtree and total masses
  void checkBody(int body, const char* what) const;
  Inertia world_inertia_;
  double total_mass_ = 0.0;
};

// How build() treats unphysical inertias and joints that move no inertia
// (docs/conventions.md, "Inertia policy"). By default a repairable defect loads
// with a warning; strict_inertia makes every such warning an error (same text).
struct InertiaPolicy {
  // Tolerance on a negative principal moment: it may go down to
  // -kNegativeMomentTolerance x the largest principal moment of any link of the
  // model; it is then treated as 0 (warning). Below that: error.
  static constexpr double kNegativeMomentTolerance = 1e-6;
  // Round-off bands, accepted silently and unchanged: a negative moment down to
  // -1e-12 x the link's largest, a triangle-inequality excess up to 1e-9 x it.
  static constexpr double kRoundOffNegative = 1e-12;
  static constexpr double kRoundOffTriangle = 1e-9;

  bool strict_inertia = false;    // every inertia / massless-joint warning is an error
  bool balance_inertia = false;   // triangle violation: all three principal moments
                                  // become their mean (MuJoCo's compiler balanceinertia)
  bool weld_massless = false;     // a joint that moves no inertia is welded (fixed)
  double massless_armature = 0.0; // > 0: such a joint gets this armature instead
};

// Builds a Model from links and joints given in any order that starts at the
// root (each joint's parent link must already exist). Fixed joints are welded.
class ModelBuilder {
 public:
  explicit ModelBuilder(std::string model_name);

  // The root link. A floating root gets a free-flyer joint named "root_joint".
  int addRoot(const std::string& link_name, const Inertia& inertia, bool floating);
  // Same, with the inertia given in its own frame (URDF <inertial><origin>),
  // placed in the link frame by `inertial_frame`: messages then quote the
  // inertia as given.
  int addRoot(const std::string& link_name, const Inertia& inertia, const Transform& inertial_frame, bool floating);

  struct JointSpec {
    std::string name;
    JointType type = JointType::Revolute;
    Transform placement;                // joint frame in the parent link frame
    Vec3 axis = Vec3::UnitZ();          // in the joint (= child link) frame; normalised
    JointLimits limits;
    double damping = 0.0;
    double armature = 0.0;
  };
  // Adds a child link connected to parent_link by the joint. Returns its link id.
  int addLink(const std::string& parent_link, const JointSpec& joint,
              const std::string& link_name, const Inertia& inertia);
  int addLink(const std::string& parent_link, const JointSpec& joint, const std::string& link_name,
              const Inertia& inertia, const Transform& inertial_frame);

  // An extra named frame attached to a link.
  void addFrame(const std::string& frame_name, const std::string& link_name,
                const Transform& placement);

  void setGravity(const Vec3& g) { gravity_ = g; }
  void setInertiaPolicy(const InertiaPolicy& p) { policy_ = p; }
  const InertiaPolicy& inertiaPolicy() const { return policy_; }

  // Validates (names, inertias, joints that move no inertia) and assembles the
  // Model. Repairable defects (see InertiaPolicy) are appended to `warnings`
  // (dropped when null) unless strict_inertia makes them errors.
  Model build(std::vector<std::string>* warnings = nullptr) const;

  // Checks that an inertia is physical, strictly (every defect throws a
  // ModelError naming `what`; the tolerances are relative to its own largest
  // principal moment).
  static void validateInertia(const Inertia& I, const std::string& what);

  // The policy for one inertia: throws ModelError for what cannot be repaired
  // (non-finite, negative or absurd mass, non-finite, non-symmetric or absurd
  // tensor, a principal moment below -kNegativeMomentTolerance x `scale`), and
  // for every defect when policy.strict_inertia; otherwise repairs it (a small
  // negative moment -> 0, a triangle violation -> kept or balanced), appends a
  // warning naming `what` and returns the inertia to use. `scale`: the largest
  // principal moment in the model (<= 0: the inertia's own).
  static Inertia checkInertia(const Inertia& I, const std::string& what, const InertiaPolicy& policy,
                              std::vector<std::string>* warnings, double scale = 0.0);

 private:
  struct Link {
    std::string name;
    int parent = -1;   // parent link id
    JointSpec joint;   // joint from the parent
    Inertia inertia;   // as given, in its own frame
    Transform inertial_frame;  // that frame in the link frame
  };
  struct ExtraFrame {
    std::string name;
    int link;
    Transform placement;
  };
  int linkId(const std::string& name) const;
  Model assemble(const std::vector<Link>& links) const;

  std::string name_;
  bool floating_ = false;
  bool has_root_ = false;
  std::vector<Link> links_;
  std::vector<ExtraFrame> extra_frames_;
  Vec3 gravity_ = Vec3(0.0, 0.0, -9.81);
  InertiaPolicy policy_;
};

}  // namespace fulcrum
