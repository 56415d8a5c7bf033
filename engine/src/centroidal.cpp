#include "fulcrum/engine/centroidal.h"

#include <cmath>

#include "fulcrum/engine/kinematics.h"
#include "check.h"
#include "pass.h"

namespace fulcrum {

const Vec3& centerOfMass(const Model& m, Data& d, const VecX& q) {
  detail::checkData(m, d, "centerOfMass");
  detail::checkQ(m, "centerOfMass", q);
  forwardKinematics(m, d, q);
  return d.com;
}

const Force& computeCentroidalMomentum(const Model& m, Data& d, const VecX& q, const VecX& v) {
  detail::checkData(m, d, "computeCentroidalMomentum");
  detail::checkQ(m, "computeCentroidalMomentum", q);
  detail::checkV(m, "computeCentroidalMomentum", "v", v);
  // One forward pass (poses, velocities, each body's momentum about data.origin
  // from its mass, CoM and rotational inertia, eq. 13 summed link by link).
  forwardKinematics(m, d, q, v);
  return d.hg;
}

const Mat6X& centroidalMomentumMatrix(const Model& m, Data& d, const VecX& q) {
  detail::checkData(m, d, "centroidalMomentumMatrix");
  detail::checkQ(m, "centroidalMomentumMatrix", q);
  detail::compositeInertias(m, d, q);
  // Column of dof k: momentum of the subtree for unit velocity, shifted to the CoM.
  const Vec3& com = d.rcom;
  for (int i = 0; i < m.nb; ++i) {
    const int k = m.v_idx[i];
    const SpatialInertia& Y = d.Ycrb[i];
    if (m.jtype[i] == JointType::Free) {
      for (int j = 0; j < 6; ++j) d.Ag.col(k + j) = (Y * Motion(Vec6(d.S0.col(j)))).m;
    } else {
      d.Ag.col(k) = (Y * d.S[i]).m;
    }
  }
  for (int k = 0; k < m.nv; ++k) {
    const Vec3 f = d.Ag.col(k).tail<3>();
    d.Ag.col(k).head<3>() -= com.cross(f);
  }
  return d.Ag;
}

double kineticEnergy(const Model& m, Data& d, const VecX& q, const VecX& v) {
  detail::checkData(m, d, "kineticEnergy");
  detail::checkQ(m, "kineticEnergy", q);
  detail::checkV(m, "kineticEnergy", "v", v);
  forwardKinematics(m, d, q, v);
  double ke = 0.0;
  for (int i = 0; i < m.nb; ++i) {
    // m |v_c|^2 + w . (R Ic R^T w), with v_c the CoM velocity.
    const Inertia& Ib = m.inertia[i];
    const Mat3& R = d.oMi[i].R;
    const Vec3 w = d.v[i].ang();
    const Vec3 c = d.ri[i] + R * Ib.c;
    const Vec3 vc = d.v[i].lin() + w.cross(c);
    const Vec3 wb = R.transpose() * w;
    ke += Ib.m * vc.squaredNorm() + wb.dot(Ib.Ic * wb);
  }
  for (int k = 0; k < m.nv; ++k) ke += m.armature[k] * v[k] * v[k];
  return 0.5 * ke;
}

double potentialEnergy(const Model& m, Data& d, const VecX& q) {
  detail::checkData(m, d, "potentialEnergy");
  detail::checkQ(m, "potentialEnergy", q);
  forwardKinematics(m, d, q);
  return -d.mass * m.gravity.dot(d.com);
}

}  // namespace fulcrum
