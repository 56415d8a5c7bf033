#include "evaluate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fulcrum/engine/engine.h"

namespace fulcrum::cli {

std::vector<std::string> linkNames(const Model& model) {
  std::vector<std::string> out;
  for (const Frame& f : model.frames)
    if (f.kind == Frame::Kind::Link) out.push_back(f.name);
  return out;
}

ModelSummary summarize(const Model& model) {
  ModelSummary s;
  s.name = model.name;
  s.floating = model.floating;
  s.bodies = model.nb;
  s.nq = model.nq;
  s.nv = model.nv;
  s.mass = model.totalMass();

  Data data(model);
  forwardKinematics(model, data, model.neutral());
  updateFramePlacements(model, data);
  double zmin = std::numeric_limits<double>::infinity();
  double zmax = -zmin;
  for (std::size_t k = 0; k < model.frames.size(); ++k) {
    if (model.frames[k].kind != Frame::Kind::Link) continue;
    ++s.links;
    zmin = std::min(zmin, data.oMf[k].p.z());
    zmax = std::max(zmax, data.oMf[k].p.z());
  }
  s.height = s.links > 0 ? zmax - zmin : 0.0;
  return s;
}

SampleResult evaluate(const Model& model, Data& data, const State& st) {
  SampleResult r;
  const int nj = model.njoints;

  const VecX ddq = aba(model, data, st.q, st.v, st.tau);
  r.qdd.resize(nj);
  for (int j = 0; j < nj; ++j) r.qdd[j] = ddq[model.jointV(j)];

  if (model.floating) {
    // ddq[0:6] = d/dt [w_B; v_B] (root-frame). With omega = R w_B and
    // pdot = R v_B:  d omega/dt = R dw_B/dt  (R' w_B = R (w_B x w_B) = 0),
    //                pddot = R (dv_B/dt + w_B x v_B).
    const Vec4 qw = st.q.segment<4>(3);
    const Mat3 R = Quat(qw[0], qw[1], qw[2], qw[3]).normalized().toRotationMatrix();
    const Vec3 wB = st.v.segment<3>(0);
    const Vec3 vB = st.v.segment<3>(3);
    r.base_angular_acceleration = R * ddq.segment<3>(0);
    r.base_linear_acceleration = R * (ddq.segment<3>(3) + wB.cross(vB));
  } else {
    const VecX& b = nonLinearEffects(model, data, st.q, st.v);
    r.bias.resize(nj);
    for (int j = 0; j < nj; ++j) r.bias[j] = b[model.jointV(j)];
  }

  const MatX& M = crba(model, data, st.q);
  r.mass_matrix.resize(nj, nj);
  for (int a = 0; a < nj; ++a)
    for (int b = 0; b < nj; ++b) r.mass_matrix(a, b) = M(model.jointV(a), model.jointV(b));

  r.kinetic_energy = kineticEnergy(model, data, st.q, st.v);
  r.potential_energy = potentialEnergy(model, data, st.q);

  forwardKinematics(model, data, st.q, st.v);
  updateFramePlacements(model, data);
  r.com = data.com;
  r.com_velocity = data.vcom;
  r.linear_momentum = data.hg.lin();
  r.angular_momentum_com = data.hg.ang();
  for (std::size_t k = 0; k < model.frames.size(); ++k)
    if (model.frames[k].kind == Frame::Kind::Link) r.links.push_back(data.oMf[k]);
  return r;
}

bool allFinite(const SampleResult& r) {
  bool ok = r.qdd.allFinite() && r.bias.allFinite() && r.mass_matrix.allFinite() &&
            r.base_linear_acceleration.allFinite() && r.base_angular_acceleration.allFinite() &&
            std::isfinite(r.kinetic_energy) && std::isfinite(r.potential_energy) && r.com.allFinite() &&
            r.com_velocity.allFinite() && r.linear_momentum.allFinite() && r.angular_momentum_com.allFinite();
  for (const Transform& X : r.links) ok = ok && X.R.allFinite() && X.p.allFinite();
  return ok;
}

}  // namespace fulcrum::cli
