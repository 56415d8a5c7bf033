#include "fulcrum/engine/rnea.h"

#include "check.h"
#include "pass.h"

namespace fulcrum {

namespace {

// Body-coordinate RNEA (RBDA Table 5.1): no world inertias are formed, the body
// inertias are constant. The centroidal sums are accumulated in the backward
// pass (subtree momentum and first mass moment, transformed to the parent),
// so they come with no extra traversal. Without them (Centroidal = false) the
// passes are RBDA's alone: the measurement of what the sums cost.
template <bool Centroidal>
const VecX& rneaImpl(const Model& m, Data& d, const VecX& q, const VecX* v, const VecX* a,
                     const std::vector<Force>* fext) {
  const Vec3 g = m.gravity;
  for (int i = 0; i < m.nb; ++i) {
    const Transform X = detail::localPose(m, i, q);
    d.liMi[i] = X;
    const int p = m.parent[i];
    if (i == 0) d.origin = X.p;
    if (fext) d.oMi[i] = p < 0 ? X : d.oMi[p] * X;
    const int k = m.v_idx[i];
    Motion& vi = d.vl[i];
    Motion& ai = d.al[i];
    // Parent acceleration (minus gravity) seen in this body's frame.
    if (p < 0) {
      ai = Motion(Vec3::Zero(), X.R.transpose() * (-g));
    } else {
      ai = X.actInv(d.al[p]);
    }
    if (m.jtype[i] == JointType::Free) {
      vi = v ? Motion(Vec6(v->segment<6>(k))) : Motion::Zero();
      if (a) ai.m += a->segment<6>(k);
    } else {
      const bool prismatic = m.jtype[i] == JointType::Prismatic;
      const int ax = m.axis_index[i];
      if (v) {
        const double qd = (*v)[k];
        vi = p < 0 ? Motion::Zero() : X.actInv(d.vl[p]);
        if (prismatic) {
          const Vec3 vJ = m.axis[i] * qd;
          // v x [0; vJ] = [0; w x vJ]
          ai.m.tail<3>() += vi.ang().cross(vJ);
          vi.m.tail<3>() += vJ;
        } else if (ax >= 0) {
          // v x [s e_k qd; 0] = [w x e_k; vlin x e_k] s qd, with cheap axis crosses.
          const double sq = m.axis_sign[i] * qd;
          ai.m.head<3>() += sq * detail::crossAxis(vi.ang(), ax);
          ai.m.tail<3>() += sq * detail::crossAxis(vi.lin(), ax);
          vi.m[ax] += sq;
        } else {
          const Vec3 wJ = m.axis[i] * qd;
          ai.m.head<3>() += vi.ang().cross(wJ);
          ai.m.tail<3>() += vi.lin().cross(wJ);
          vi.m.head<3>() += wJ;
        }
      } else {
        vi = Motion::Zero();
      }
      if (a) {
        if (prismatic) {
          ai.m.tail<3>() += m.axis[i] * (*a)[k];
        } else {
          ai.m.head<3>() += m.axis[i] * (*a)[k];
        }
      }
    }
    const SpatialInertia& Y = m.inertia_compact[i];
    Force& fi = d.f[i];
    fi = Y * ai;
    if (v) {
      Force& h = d.hs[i];
      h = Y * vi;
      fi += cross(vi, h);
    }
    if (fext) {
      // fext: world axes about the body origin; into body axes is a rotation.
      const Mat3& R = d.oMi[i].R;
      const Force& F = (*fext)[i];
      fi.m.head<3>().noalias() -= R.transpose() * F.ang();
      fi.m.tail<3>().noalias() -= R.transpose() * F.lin();
    }
    if constexpr (Centroidal) d.mcs[i] = Y.h;
  }
  Vec3 mc = Vec3::Zero();
  Force hO;
  for (int i = m.nb - 1; i >= 0; --i) {
    const int k = m.v_idx[i];
    const Force& fi = d.f[i];
    if (m.jtype[i] == JointType::Free) {
      d.tau.segment<6>(k) = fi.m;  // already in root coordinates
    } else {
      double t = m.jtype[i] == JointType::Prismatic ? m.axis[i].dot(fi.lin()) : m.axis[i].dot(fi.ang());
      if (a) t += m.armature[k] * (*a)[k];
      if (v) t += m.damping[k] * (*v)[k];
      d.tau[k] = t;
    }
    const Transform& X = d.liMi[i];
    const int p = m.parent[i];
    if (p >= 0) {
      d.f[p] += X.act(fi);
      if constexpr (Centroidal) {
        d.mcs[p] += X.R * d.mcs[i] + m.subtree_mass[i] * X.p;
        if (v) d.hs[p] += X.act(d.hs[i]);
      }
    } else if constexpr (Centroidal) {
      // A root: world axes about data.origin (body 0's origin), so only a
      // rotation for body 0, whatever its distance from the world origin.
      const Transform Xo(X.R, i == 0 ? Vec3::Zero() : Vec3(X.p - d.origin));
      mc += Xo.R * d.mcs[i] + m.subtree_mass[i] * Xo.p;
      if (v) hO += Xo.act(d.hs[i]);
    }
  }
  if constexpr (Centroidal) {
    if (v) {
      detail::finishCentroidal(m, d, mc, hO);
    } else {
      detail::finishCom(m, d, mc);
    }
  }
  return d.tau;
}

}  // namespace

const VecX& rnea(const Model& m, Data& d, const VecX& q, const VecX& v, const VecX& a,
                 const std::vector<Force>* fext) {
  detail::checkData(m, d, "rnea");
  detail::checkQ(m, "rnea", q);
  detail::checkV(m, "rnea", "v", v);
  detail::checkV(m, "rnea", "a", a);
  detail::checkFext(m, "rnea", fext);
  return rneaImpl<true>(m, d, q, &v, &a, fext);
}

const VecX& nonLinearEffects(const Model& m, Data& d, const VecX& q, const VecX& v) {
  detail::checkData(m, d, "nonLinearEffects");
  detail::checkQ(m, "nonLinearEffects", q);
  detail::checkV(m, "nonLinearEffects", "v", v);
  return rneaImpl<true>(m, d, q, &v, nullptr, nullptr);
}

const VecX& generalizedGravity(const Model& m, Data& d, const VecX& q) {
  detail::checkData(m, d, "generalizedGravity");
  detail::checkQ(m, "generalizedGravity", q);
  return rneaImpl<true>(m, d, q, nullptr, nullptr, nullptr);
}

namespace detail {
// Measurement hook (bench/engine_hooks.h), not API: rnea(q, v, a) without the
// in-pass centroidal sums, to cost them (docs/performance.md).
const VecX& rneaWithoutCentroidal(const Model& m, Data& d, const VecX& q, const VecX& v, const VecX& a) {
  return rneaImpl<false>(m, d, q, &v, &a, nullptr);
}
}  // namespace detail

}  // namespace fulcrum
