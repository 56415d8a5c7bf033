// MuJoCo as an independent oracle for Fulcrum's dynamics (tests only).
//
// MuJoCo parses the URDF itself (its own parser, its own tree), so a match
// checks Fulcrum's URDF loader as well as its algorithms. See docs/oracle.md.
//
// Everything MuJoCo computes is converted to Fulcrum's conventions here:
//   Fulcrum floating base: q = [p, quat wxyz, joints], v = [w_B, v_B, joints]
//     (root angular velocity and root-origin velocity, ROOT coordinates).
//   MuJoCo free joint:     qpos = [p, quat wxyz],     qvel = [v_world, w_B]
//     (root-origin velocity in WORLD coordinates, angular velocity in root
//     coordinates), qacc = d/dt qvel.
// With R the root orientation, v_mj = T(q) v_f where T maps
//   [w_B; v_B] -> [R v_B; w_B]   (identity on the joints, reordered by name).
// T is orthogonal, so v_f = T^T v_mj, and by duality (power is invariant)
// generalized forces map as f_f = T^T f_mj and M_f = T^T M_mj T. T depends on
// q, so accelerations pick up dT/dt v:
//   a_mj = T a_f + Tdot v,   Tdot v = [R (w_B x v_B); 0; 0...],
// and the bias forces b_f = T^T (b_mj + M_mj Tdot v).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "fulcrum/engine/engine.h"

namespace fulcrum::oracle {

// ---------------------------------------------------------------------------
// URDF preparation (pure text transform)
// ---------------------------------------------------------------------------
struct MujocoUrdfOptions {
  // Attach the root link to MuJoCo's world body with a URDF "floating" joint
  // (MuJoCo turns it into a free joint; a link named "world" is its world body).
  bool floating = false;
  std::string root_link;                    // needed when floating
  std::string free_joint_name = "oracle_free_joint";
  // MuJoCo's default: weld bodies on fixed joints into their parent (fewer
  // bodies, faster; link names and exact inertias are then lost). Off here.
  bool fuse_static = false;
};

// Removes comments, <visual>, <collision> and any <mujoco> element, and adds
//   <mujoco><compiler fusestatic="false" discardvisual="true"   ("true" with fuse_static)
//                     balanceinertia="false" inertiafromgeom="false"/></mujoco>
// Throws std::runtime_error on malformed input (unterminated element).
std::string urdfForMujoco(const std::string& urdf_xml, const MujocoUrdfOptions& options);

// ---------------------------------------------------------------------------
// A loaded MuJoCo model + data
// ---------------------------------------------------------------------------
class MujocoModel {
 public:
  // Loads `urdf_path` through urdfForMujoco (written to a temporary file).
  // Returns nullptr and fills *error when MuJoCo refuses the model.
  static std::unique_ptr<MujocoModel> loadUrdf(const std::string& urdf_path, bool floating,
                                               std::string* error, bool fuse_static = false);
  ~MujocoModel();
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;

  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::string free_joint_name;  // empty for a fixed base
  std::vector<double> urdf_damping;  // dof_damping as MuJoCo read it, saved by neutralize()

  // Zero damping, armature, friction loss and stiffness; disable contacts,
  // every constraint, passive forces and actuation. Gravity stays.
  void neutralize();

  // Replaces MuJoCo's own diagonalisation of each URDF inertia tensor by an
  // exact one (Eigen's self-adjoint solver on the tensor rotated into the link
  // frame, urdfdom-parsed). Returns the largest relative difference between
  // the tensor MuJoCo had built (about the CoM, link axes) and the exact one,
  // max |I_mj - I| / max |I| per link. Throws if a body/link pair does not
  // match (name, mass, CoM).
  double writeExactInertias(const std::string& urdf_path);

 private:
  MujocoModel() = default;
};

// ---------------------------------------------------------------------------
// Coordinate map between a Fulcrum model and a MuJoCo model of the same robot
// ---------------------------------------------------------------------------
class StateMap {
 public:
  // Matches joints by name. Throws std::runtime_error naming any mismatch
  // (missing joint, type, count, floating/fixed).
  StateMap(const Model& fm, const MujocoModel& mj);

  // Fulcrum v index of each MuJoCo dof (free joint: [vx vy vz wx wy wz] of MuJoCo
  // maps to Fulcrum [3 4 5 0 1 2], but see T() for the rotation).
  const std::vector<int>& fulcrumDofOfMujocoDof() const { return f_of_mj_dof_; }

  // T(q) as a dense nv x nv matrix (rows MuJoCo dofs, columns Fulcrum dofs).
  MatX T(const VecX& q) const;
  // Tdot(q, v) v, in MuJoCo dof order.
  VecX Tdotv(const VecX& q, const VecX& v) const;

  // Writes qpos and qvel (Fulcrum q, v -> MuJoCo).
  void setState(const VecX& q, const VecX& v, mjData* d) const;

  // Generalized force in MuJoCo dof order from a Fulcrum one (f_mj = T f_f,
  // the inverse of f_f = T^T f_mj).
  VecX forceToMujoco(const VecX& q, const VecX& f) const;

  int nv() const { return nv_; }
  bool floating() const { return floating_; }

 private:
  bool floating_ = false;
  int nv_ = 0;
  int free_qadr_ = -1, free_vadr_ = -1;  // MuJoCo addresses of the free joint
  std::vector<int> mj_qadr_;            // per Fulcrum named joint: MuJoCo qpos address
  std::vector<int> mj_vadr_;            // per Fulcrum named joint: MuJoCo dof address
  std::vector<int> f_q_, f_v_;          // per Fulcrum named joint: Fulcrum q / v index
  std::vector<int> f_of_mj_dof_;
};

// ---------------------------------------------------------------------------
// One evaluation of MuJoCo at a Fulcrum state, in Fulcrum conventions
// ---------------------------------------------------------------------------
struct MujocoResult {
  MatX M;          // T^T M_mj T
  VecX bias;       // T^T (qfrc_bias + M_mj Tdot v)
  VecX ddq;        // T^T (qacc - Tdot v), forward dynamics with tau and fext
  VecX tau_inv;    // T^T qfrc_inverse for the acceleration `a` (no fext)
  double mass = 0; // sum of body masses
  Vec3 com;        // subtree_com of the world body
  Vec3 lin_mom;    // total linear momentum (subtree_linvel[0] * mass)
  Vec3 ang_mom;    // angular momentum about the CoM (subtree_angmom[0])
  // World pose of each MuJoCo body, by name (for frame checks).
  std::vector<std::string> body_names;
  std::vector<Transform> body_pose;
};

// tau: Fulcrum generalized force (for a floating base its first 6 entries are
// ignored, as in Fulcrum's aba: the free joint is passive). fext: one spatial
// force per Fulcrum body (world axes about the body origin), applied
// to the MuJoCo body named model.body_names[b] as xfrc_applied at its xipos.
MujocoResult evaluateMujoco(const Model& fm, const StateMap& map, MujocoModel& mj, const VecX& q,
                            const VecX& v, const VecX& tau, const std::vector<Force>* fext,
                            const VecX& a);

}  // namespace fulcrum::oracle
