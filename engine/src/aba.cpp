#include "fulcrum/engine/aba.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "check.h"
#include "pass.h"

namespace fulcrum {

namespace {
const VecX& abaPasses23(const Model& m, Data& d, const VecX& v, const VecX& tau);

// A joint's articulated inertia D is (numerically) zero: the joint's subtree
// has no inertia about its axis once its own children's joints are free (e.g.
// a massless link between two coaxial joints), so M is singular.
[[noreturn]] void singularJoint(const Model& m, int body, double D, double scale) {
  std::string joint = "body " + std::to_string(body);
  for (int j = 0; j < m.njoints; ++j)
    if (m.joint_body[j] == body) joint = "joint '" + m.joint_names[j] + "'";
  throw ModelError("aba: the articulated inertia of " + joint + " is singular (D = " + formatNumber(D) +
                   (scale > 0.0 ? ", largest D below it " + formatNumber(scale) : std::string()) +
                   "): its subtree has no inertia about the joint axis; give the joint armature, weld it, or add mass");
}
}  // namespace

namespace {
// Pass-1 dynamics of body i once its pose and velocity are known: world
// inertia (articulated inertia seed), velocity-product term c = v x vJ, bias
// force pA = v x* (I v) - fext. Returns the body's momentum I v.
inline Force abaBodyStep(const Model& m, Data& d, int i, const Motion& vJ, const std::vector<Force>* fext, Vec3& mc) {
  SpatialInertia Y;
  detail::worldInertia(m, d, i, Y);
  Y.writeMatrix(d.IA[i]);
  d.Dsub[i] = 0.0;
  d.c[i] = m.jtype[i] == JointType::Free ? Motion::Zero() : cross(d.v[i], vJ);
  const Force h = Y * d.v[i];
  mc += Y.h;
  d.f[i] = cross(d.v[i], h);
  if (fext) d.f[i] -= detail::fextAboutOrigin(d, i, (*fext)[i]);
  return h;
}
}  // namespace

const VecX& aba(const Model& m, Data& d, const VecX& q, const VecX& v, const VecX& tau,
                const std::vector<Force>* fext) {
  detail::checkData(m, d, "aba");
  detail::checkQ(m, "aba", q);
  detail::checkV(m, "aba", "v", v);
  detail::checkV(m, "aba", "tau", tau);
  detail::checkFext(m, "aba", fext);
  // Pass 1 (root to leaves): kinematics, velocities, bias forces pA = v x* I v - fext.
  Vec3 mc = Vec3::Zero();
  Force hO;
  Motion vJ;
  for (int i = 0; i < m.nb; ++i) {
    detail::poseStep(m, d, i, q);
    detail::velocityStep(m, d, i, v, vJ);
    hO += abaBodyStep(m, d, i, vJ, fext, mc);
  }
  detail::finishCentroidal(m, d, mc, hO);
  return abaPasses23(m, d, v, tau);
}

const VecX& abaWithKinematics(const Model& m, Data& d, const VecX& v, const VecX& tau,
                              const std::vector<Force>* fext) {
  detail::checkData(m, d, "abaWithKinematics");
  detail::checkV(m, "abaWithKinematics", "v", v);
  detail::checkV(m, "abaWithKinematics", "tau", tau);
  detail::checkFext(m, "abaWithKinematics", fext);
  Vec3 mc = Vec3::Zero();  // (the centroidal sums are forwardKinematics')
  for (int i = 0; i < m.nb; ++i) {
    Motion vJ;
    if (m.jtype[i] == JointType::Free) vJ = d.v[i];
    else vJ = d.S[i] * v[m.v_idx[i]];
    abaBodyStep(m, d, i, vJ, fext, mc);
  }
  return abaPasses23(m, d, v, tau);
}

namespace {

const VecX& abaPasses23(const Model& m, Data& d, const VecX& v, const VecX& tau) {
  // Pass 2 (leaves to root): articulated inertias IA and bias forces pA.
  // In world coordinates the parent update is a plain sum. A D that is not
  // positive, or below 1e-11 of the largest D below it (what is left of a
  // cancellation), is a singular mass matrix: reported, never divided by.
  // (Dsub was zeroed by pass 1.)
  for (int i = m.nb - 1; i >= 0; --i) {
    if (m.jtype[i] == JointType::Free) continue;  // only the root can be free
    const int k = m.v_idx[i];
    const Vec6& s = d.S[i].m;
    Vec6& U = d.U[i];
    U.noalias() = d.IA[i] * s;
    const double D = s.dot(U) + m.armature[k] + d.implicit_diagonal[k];
    const double u = tau[k] - m.damping[k] * v[k] - s.dot(d.f[i].m);
    d.D[i] = D;
    d.u[i] = u;
    if (!(D > 0.0) || !std::isfinite(D) || D < 1e-11 * d.Dsub[i]) singularJoint(m, i, D, d.Dsub[i]);
    const int p = m.parent[i];
    if (p < 0) continue;
    d.Dsub[p] = std::max(d.Dsub[p], std::max(D, d.Dsub[i]));
    const double Dinv = 1.0 / D;
    // pa = pA + Ia c + U u / D, with Ia = IA - U U^T / D.
    const Vec6& c = d.c[i].m;
    const Vec6 Ic = d.IA[i] * c;
    const double Uc = U.dot(c);
    d.f[p].m += d.f[i].m + Ic + U * ((u - Uc) * Dinv);
    // One sweep over the 36 entries: IA_p += IA - U U^T / D.
    d.IA[p] += d.IA[i] - (U * Dinv) * U.transpose();
  }

  // Pass 3 (root to leaves): accelerations. Bodies carry a - a_gravity.
  const Motion ag = detail::gravityMotion(m);
  for (int i = 0; i < m.nb; ++i) {
    const int k = m.v_idx[i];
    const int p = m.parent[i];
    if (m.jtype[i] == JointType::Free) {
      // The free-flyer has no joint torque: IA a' = -pA.
      d.llt0.compute(d.IA[i]);
      if (d.llt0.info() != Eigen::Success || !(d.llt0.matrixLLT().diagonal().minCoeff() > 0.0))
        throw ModelError("aba: the articulated inertia of the free-flyer is not positive definite (a massless or "
                         "inertia-free floating robot)");
      const Vec6 a0 = d.llt0.solve(Vec6(-d.f[i].m));
      d.a[i] = Motion(a0);
      // True acceleration adds gravity back; the root-frame velocity derivative
      // is S0^-1 a (the velocity-product term of a free joint is zero).
      // Root axes about the root origin: ri of the free-flyer (body 0) is zero.
      const Mat3& R = d.oMi[i].R;
      const Vec6 at = a0 + ag.m;
      d.ddq.segment<3>(k).noalias() = R.transpose() * at.head<3>();
      d.ddq.segment<3>(k + 3).noalias() = R.transpose() * (at.tail<3>() - d.ri[i].cross(at.head<3>()));
      continue;
    }
    Motion ai = d.c[i];
    ai += p < 0 ? Motion(Vec6(-ag.m)) : d.a[p];
    const double qdd = (d.u[i] - d.U[i].dot(ai.m)) / d.D[i];
    d.ddq[k] = qdd;
    ai += d.S[i] * qdd;
    d.a[i] = ai;
  }
  for (int i = 0; i < m.nb; ++i) d.a[i] += ag;
  return d.ddq;
}

}  // namespace

}  // namespace fulcrum
