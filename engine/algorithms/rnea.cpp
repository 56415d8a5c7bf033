#include "engine/algorithms/rnea.h"

#include "engine/algorithms/pass.h"

namespace fulcrum {

namespace {

// mode: 0 full, 1 zero acceleration, 2 gravity only (zero v and a).
const VecX& rneaImpl(const Model& m, Data& d, const VecX& q, const VecX* v, const VecX* a,
                     const std::vector<Force>* fext) {
  const Motion ag = detail::gravityMotion(m);
  Vec3 mc = Vec3::Zero();
  Force hO;
  // Forward pass: kinematics, accelerations (with the fictitious -g), body forces.
  for (int i = 0; i < m.nb; ++i) {
    detail::poseStep(m, d, i, q);
    mc += detail::inertiaStep(m, d, i);
    const int p = m.parent[i];
    const bool free = m.jtype[i] == JointType::Free;
    Motion ai;
    if (v) {
      detail::velocityStep(m, d, i, *v);
      hO += d.h[i];
      ai = d.c[i];
    } else {
      d.v[i] = Motion::Zero();
      d.c[i] = Motion::Zero();
      d.h[i] = Force::Zero();
    }
    if (a) {
      if (free) {
        ai.m.noalias() += d.S0 * a->segment<6>(m.v_idx[i]);
      } else {
        ai += d.S[i] * (*a)[m.v_idx[i]];
      }
    }
    ai += p < 0 ? Motion(Vec6(-ag.m)) : d.a[p];
    d.a[i] = ai;
    d.f[i].m.noalias() = d.oI[i] * ai.m;
    if (v) d.f[i] += cross(d.v[i], d.h[i]);
    if (fext) d.f[i] -= (*fext)[i];
  }
  if (v) {
    detail::finishCentroidal(m, d, mc, hO);
  } else {
    detail::finishCom(m, d, mc);
  }
  // Backward pass: project on the joint axes, accumulate into the parents.
  for (int i = m.nb - 1; i >= 0; --i) {
    const int k = m.v_idx[i];
    if (m.jtype[i] == JointType::Free) {
      // Root-frame wrench: S0^T f expresses the world force in the root frame.
      d.tau.segment<6>(k).noalias() = d.S0.transpose() * d.f[i].m;
    } else {
      double t = dot(d.f[i], d.S[i]);
      if (a) t += m.armature[k] * (*a)[k];
      if (v) t += m.damping[k] * (*v)[k];
      d.tau[k] = t;
    }
    const int p = m.parent[i];
    if (p >= 0) d.f[p] += d.f[i];
  }
  return d.tau;
}

}  // namespace

const VecX& rnea(const Model& m, Data& d, const VecX& q, const VecX& v, const VecX& a,
                 const std::vector<Force>* fext) {
  return rneaImpl(m, d, q, &v, &a, fext);
}

const VecX& nonLinearEffects(const Model& m, Data& d, const VecX& q, const VecX& v) {
  return rneaImpl(m, d, q, &v, nullptr, nullptr);
}

const VecX& generalizedGravity(const Model& m, Data& d, const VecX& q) {
  return rneaImpl(m, d, q, nullptr, nullptr, nullptr);
}

}  // namespace fulcrum
