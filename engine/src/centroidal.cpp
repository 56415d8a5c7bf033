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
  // Independent body-frame recursion: local velocities, then eq. 13 summed link by link.
  Vec3 mr = m.worldInertia().m * m.worldInertia().c;  // sum m_i r_i
  Vec3 P = Vec3::Zero();                           // sum m_i dr_i/dt
  Vec3 Lo = Vec3::Zero();                          // angular momentum about the world origin
  for (int i = 0; i < m.nb; ++i) {
    const int p = m.parent[i];
    Transform X;   // pose of body i in its parent
    Motion vloc;   // body velocity in body coordinates
    const int iq = m.q_idx[i], iv = m.v_idx[i];
    if (m.jtype[i] == JointType::Free) {
      const Quat Q = Quat(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6]).normalized();
      X = Transform(Q.toRotationMatrix(), Vec3(q[iq], q[iq + 1], q[iq + 2]));
      vloc = Motion(Vec3(v.segment<3>(iv)), Vec3(v.segment<3>(iv + 3)));
    } else {
      if (m.jtype[i] == JointType::Prismatic) {
        X = Transform(m.Xtree[i].R, m.Xtree[i].p + m.Xtree[i].R * m.axis[i] * q[iq]);
        vloc = Motion(Vec3::Zero(), m.axis[i] * v[iv]);
      } else {
        const Eigen::AngleAxisd aa(q[iq], m.axis[i]);
        X = Transform(m.Xtree[i].R * aa.toRotationMatrix(), m.Xtree[i].p);
        vloc = Motion(m.axis[i] * v[iv], Vec3::Zero());
      }
      if (p >= 0) vloc += X.actInv(d.v[p]);  // d.v holds body-frame velocities here
    }
    d.oMi[i] = p < 0 ? X : d.oMi[p] * X;
    d.v[i] = vloc;
    const Inertia& I = m.inertia[i];
    const Transform& O = d.oMi[i];
    const Vec3 w = vloc.ang();
    const Vec3 r = O.actPoint(I.c);                          // link CoM, world
    const Vec3 rdot = O.R * (vloc.lin() + w.cross(I.c));    // its velocity, world
    mr += I.m * r;
    P += I.m * rdot;
    Lo += r.cross(I.m * rdot) + O.R * (I.Ic * w);          // eq. 13 term
  }
  d.mass = m.totalMass();
  d.com = d.mass > 0.0 ? Vec3(mr / d.mass) : Vec3::Zero();
  d.vcom = d.mass > 0.0 ? Vec3(P / d.mass) : Vec3::Zero();
  d.hO = Force(Lo, P);
  d.hg = Force(Lo - d.com.cross(P), P);
  // d.v was used as body-frame scratch: restore the world-frame convention.
  for (int i = 0; i < m.nb; ++i) d.v[i] = d.oMi[i].act(d.v[i]);
  return d.hg;
}

const Mat6X& centroidalMomentumMatrix(const Model& m, Data& d, const VecX& q) {
  detail::checkData(m, d, "centroidalMomentumMatrix");
  detail::checkQ(m, "centroidalMomentumMatrix", q);
  Vec3 mc = Vec3::Zero();
  for (int i = 0; i < m.nb; ++i) {
    detail::poseStep(m, d, i, q);
    mc += detail::inertiaStep(m, d, i);
    d.IA[i] = d.oI[i];
  }
  detail::finishCom(m, d, mc);
  for (int i = m.nb - 1; i >= 0; --i) {
    const int p = m.parent[i];
    if (p >= 0) d.IA[p] += d.IA[i];
  }
  // Column of dof k: momentum of the subtree for unit velocity, shifted to the CoM.
  for (int i = 0; i < m.nb; ++i) {
    const int k = m.v_idx[i];
    if (m.jtype[i] == JointType::Free) {
      d.Ag.block<6, 6>(0, k).noalias() = d.IA[i] * d.S0;
    } else {
      d.Ag.col(k).noalias() = d.IA[i] * d.S[i].m;
    }
  }
  for (int k = 0; k < m.nv; ++k) {
    const Vec3 f = d.Ag.col(k).tail<3>();
    d.Ag.col(k).head<3>() -= d.com.cross(f);
  }
  return d.Ag;
}

double kineticEnergy(const Model& m, Data& d, const VecX& q, const VecX& v) {
  detail::checkData(m, d, "kineticEnergy");
  detail::checkQ(m, "kineticEnergy", q);
  detail::checkV(m, "kineticEnergy", "v", v);
  forwardKinematics(m, d, q, v);
  double ke = 0.0;
  for (int i = 0; i < m.nb; ++i) ke += dot(d.h[i], d.v[i]);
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
