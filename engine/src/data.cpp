#include "fulcrum/engine/data.h"

namespace fulcrum {

Data::Data(const Model& m)
    : oMi(m.nb),
      ri(m.nb, Vec3::Zero()),
      S(m.nb),
      v(m.nb),
      a(m.nb),
      c(m.nb),
      Ycrb(m.nb),
      oMf(m.frames.size()),
      liMi(m.nb),
      vl(m.nb),
      al(m.nb),
      hs(m.nb),
      mcs(m.nb, Vec3::Zero()),
      f(m.nb),
      IA(m.nb, Mat6::Zero()),
      U(m.nb, Vec6::Zero()),
      D(m.nb, 0.0),
      u(m.nb, 0.0),
      Dsub(m.nb, 0.0),
      tau(VecX::Zero(m.nv)),
      ddq(VecX::Zero(m.nv)),
      implicit_diagonal(VecX::Zero(m.nv)),
      M(MatX::Zero(m.nv, m.nv)),
      L(MatX::Zero(m.nv, m.nv)),
      tmp(VecX::Zero(m.nv)),
      J(Mat6X::Zero(6, m.nv)),
      Ag(Mat6X::Zero(6, m.nv)) {
  model_nq = m.nq;
  model_nv = m.nv;
  model_nb = m.nb;
  model_nframes = static_cast<int>(m.frames.size());
  mass = m.totalMass();
  // Frames welded to the world never move: set them once.
  for (size_t k = 0; k < m.frames.size(); ++k)
    if (m.frames[k].body < 0) oMf[k] = m.frames[k].placement;
  llt0.compute(Mat6::Identity());
}

}  // namespace fulcrum
