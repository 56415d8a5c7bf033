#include "fulcrum/engine/crba.h"

#include "check.h"
#include "pass.h"

namespace fulcrum {

namespace detail {
// Poses and composite inertias (world axes about the origin) of every subtree
// into d.Ycrb; data.com. Shared by crba and centroidalMomentumMatrix.
void compositeInertias(const Model& m, Data& d, const VecX& q) {
  for (int i = 0; i < m.nb; ++i) {
    poseStep(m, d, i, q);
    worldInertia(m, d, i, d.Ycrb[i]);
  }
  // About a common point, composite inertias are plain sums.
  for (int i = m.nb - 1; i >= 0; --i) {
    const int p = m.parent[i];
    if (p >= 0) d.Ycrb[p] += d.Ycrb[i];
  }
  Vec3 mc = Vec3::Zero();
  for (int i = 0; i < m.nb; ++i)
    if (m.parent[i] < 0) mc += d.Ycrb[i].h;
  finishCom(m, d, mc);
}
}  // namespace detail

const MatX& crba(const Model& m, Data& d, const VecX& q) {
  detail::checkData(m, d, "crba");
  detail::checkQ(m, "crba", q);
  detail::compositeInertias(m, d, q);
  for (int i = m.nb - 1; i >= 0; --i) {
    const int k = m.v_idx[i];
    const SpatialInertia& Y = d.Ycrb[i];
    if (m.jtype[i] == JointType::Free) {
      // S0 = diag(R, R) about the root origin: the block is the composite
      // inertia in root axes, [[R^T Io R, R^T [h]x R], [.., m 1]].
      const Mat3& R = d.oMi[i].R;
      Mat3 T;
      T.noalias() = R.transpose() * Y.Io;
      Mat3 Iroot;
      Iroot.noalias() = T * R;
      const Vec3 hr = R.transpose() * Y.h;
      SpatialInertia Yr;
      Yr.m = Y.m;
      Yr.h = hr;
      Yr.Io = Iroot;
      const Mat6 Mb = Yr.matrix();
      d.M.block<6, 6>(k, k) = Mb.selfadjointView<Eigen::Upper>();
      continue;
    }
    const Force F = Y * d.S[i];
    d.M(k, k) = dot(F, d.S[i]) + m.armature[k];
    for (int j = m.parent[i]; j >= 0; j = m.parent[j]) {
      const int kj = m.v_idx[j];
      if (m.jtype[j] == JointType::Free) {
        const Mat3& R = d.oMi[j].R;
        d.M.block<3, 1>(kj, k).noalias() = R.transpose() * F.ang();
        d.M.block<3, 1>(kj + 3, k).noalias() = R.transpose() * F.lin();
        d.M.block<1, 6>(k, kj) = d.M.block<6, 1>(kj, k).transpose();
      } else {
        const double x = dot(F, d.S[j]);
        d.M(kj, k) = x;
        d.M(k, kj) = x;
      }
    }
  }
  return d.M;
}

void factorLTDL(const Model& m, Data& d) {
  detail::checkData(m, d, "factorLTDL");
  const int n = m.nv;
  MatX& H = d.L;
  H = d.M;  // same size: no allocation
  const std::vector<int>& lambda = m.dof_parent;
  for (int k = n - 1; k >= 0; --k) {
    if (!(H(k, k) > 0.0)) {
      std::string joint = "root_joint";
      for (int j = 0; j < m.njoints; ++j)
        if (m.jointV(j) == k) joint = m.joint_names[j];
      throw ModelError("LTDL: mass matrix is not positive definite at dof " + std::to_string(k) + " (joint '" + joint +
                       "', pivot " + formatNumber(H(k, k)) + ")");
    }
    for (int i = lambda[k]; i >= 0; i = lambda[i]) {
      const double a = H(k, i) / H(k, k);
      for (int j = i; j >= 0; j = lambda[j]) H(i, j) -= a * H(k, j);
      H(k, i) = a;
    }
  }
}

void solveLTDL(const Model& m, const Data& d, Eigen::Ref<VecX> b) {
  detail::checkData(m, d, "solveLTDL");
  detail::checkSize(m, "solveLTDL", "b", b.size(), m.nv);
  const int n = m.nv;
  const MatX& L = d.L;
  const std::vector<int>& lambda = m.dof_parent;
  for (int k = n - 1; k >= 0; --k)
    for (int i = lambda[k]; i >= 0; i = lambda[i]) b[i] -= L(k, i) * b[k];
  for (int k = 0; k < n; ++k) b[k] /= L(k, k);
  for (int k = 0; k < n; ++k)
    for (int i = lambda[k]; i >= 0; i = lambda[i]) b[k] -= L(k, i) * b[i];
}

}  // namespace fulcrum
