// Data: every buffer the algorithms write, sized once from a Model.
//
// Algorithms are free functions (const Model&, Data&, inputs) and never touch
// the heap: everything below is allocated by the constructor. One Model can
// serve many Data objects (one per thread).
//
// Spatial quantities are in world axes and taken about data.origin, a point
// on the robot (the world position of body 0's frame, set by every call),
// unless the comment says otherwise. Taking them about a point on the robot
// keeps them exact however far from the world origin the robot is (see
// docs/conventions.md, "Where spatial quantities are taken").
#pragma once

#include <vector>

#include <Eigen/Cholesky>

#include "fulcrum/engine/model.h"

namespace fulcrum {

struct Data {
  explicit Data(const Model& model);

  // The sizes of the Model this Data was made for. Every algorithm checks them
  // (and the sizes of its inputs) and throws std::invalid_argument naming the
  // function and the mismatch, in release builds too (as Pinocchio's checkData).
  int model_nq = 0, model_nv = 0, model_nb = 0, model_nframes = 0;
  bool matches(const Model& m) const {
    return model_nq == m.nq && model_nv == m.nv && model_nb == m.nb && model_nframes == static_cast<int>(m.frames.size());
  }

  // --- kinematics (forwardKinematics, and the first pass of every algorithm) --
  Vec3 origin = Vec3::Zero();   // world point the spatial quantities are about (body 0's frame origin)
  std::vector<Transform> oMi;   // [nb] world pose of each body frame
  std::vector<Vec3> ri;         // [nb] oMi[i].p - origin, computed along the tree (exact, not by subtraction)
  std::vector<Motion> S;        // [nb] joint motion subspace, world axes about origin (1-DoF joints)
  Mat6 S0 = Mat6::Zero();       // free-flyer motion subspace (world axes), floating base only
  std::vector<Motion> v;        // [nb] body spatial velocity, world axes about origin
  std::vector<Motion> a;        // [nb] body spatial acceleration, world axes about origin
  std::vector<Motion> c;        // [nb] aba: velocity-product acceleration v x S qdot
  std::vector<SpatialInertia> Ycrb;  // [nb] crba/CMM: composite inertia of each subtree, world axes about origin
  std::vector<Transform> oMf;   // [nframes] world pose of each frame

  // --- body-frame quantities (rnea works in body coordinates) ---------------
  std::vector<Transform> liMi;  // [nb] pose of body i in its parent (world for roots)
  std::vector<Motion> vl;       // [nb] body velocity, body coordinates
  std::vector<Motion> al;       // [nb] body acceleration minus gravity, body coordinates
  std::vector<Force> hs;        // [nb] momentum of the subtree of i, body coordinates
  std::vector<Vec3> mcs;        // [nb] sum m r_com over the subtree of i, body coordinates

  // --- dynamics workspaces ----------------------------------------------------
  std::vector<Force> f;         // [nb] RNEA body forces (body coordinates) / ABA bias forces pA (world axes about origin)
  std::vector<Mat6> IA;         // [nb] articulated (ABA) or composite (CRBA) inertias
  std::vector<Vec6> U;          // [nb] IA S
  std::vector<double> D;        // [nb] S^T IA S + armature
  std::vector<double> u;        // [nb] tau - S^T pA
  std::vector<double> Dsub;     // [nb] ABA: the largest D below each body (the singularity test's scale)
  Mat6 U0 = Mat6::Zero();       // free-flyer IA S0
  Eigen::LLT<Mat6> llt0;        // Cholesky factor of the free-flyer articulated inertia

  // --- outputs ----------------------------------------------------------------
  VecX tau;                     // [nv] rnea / bias / gravity output
  VecX ddq;                     // [nv] aba output
  // [nv] extra joint-space inertia diagonal that aba adds to the armature, for
  // implicit integration of joint damping (the World's servos: dt K). Zero
  // unless a caller sets it; aba then solves (M + diag(this)) qdd = tau - bias.
  VecX implicit_diagonal;
  MatX M;                       // [nv x nv] crba output (both triangles filled)
  MatX L;                       // [nv x nv] LTDL factor: unit lower triangle, D on diagonal
  VecX tmp;                     // [nv] solver scratch
  Mat6X J;                      // [6 x nv] frame Jacobian output
  Mat6X Ag;                     // [6 x nv] centroidal momentum matrix

  // --- centroidal quantities (world axes) -------------------------------------
  // Filled by forwardKinematics/rnea/aba in-pass, and by the from-scratch routines.
  double mass = 0.0;            // total mass (world-welded links included)
  Vec3 com = Vec3::Zero();      // centre of mass r_G (world)
  Vec3 rcom = Vec3::Zero();     // r_G - origin, formed from the sums about the origin
  Vec3 vcom = Vec3::Zero();     // its velocity dr_G/dt
  Force hO;                     // total spatial momentum, world axes about data.origin
  Force hg;                     // centroidal momentum: [L about CoM; linear momentum]
  Vec3 acom = Vec3::Zero();     // CoM acceleration (after rnea/aba with acceleration)
};

}  // namespace fulcrum
