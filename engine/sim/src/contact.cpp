#include "fulcrum/sim/contact.h"

#include <cmath>

#include "fulcrum/engine/kinematics.h"

namespace fulcrum::sim {

namespace {

bool positiveFinite(double x) { return std::isfinite(x) && x > 0.0; }
bool nonNegativeFinite(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

ContactModel::ContactModel(const Model& model, const std::vector<SoleSpec>& specs) {
  for (const SoleSpec& s : specs) {
    const std::string who = "sole '" + s.name + "'";
    for (const Sole& o : soles_)
      if (o.spec.name == s.name) throw ModelError("duplicate sole name '" + s.name + "'");
    const int f = model.frameIndex(s.frame);
    if (f < 0) throw ModelError(who + ": unknown frame '" + s.frame + "' in model '" + model.name + "'");
    const Frame& F = model.frames[f];
    if (F.body < 0) throw ModelError(who + ": frame '" + s.frame + "' is welded to the world, it cannot touch the ground");
    if (!positiveFinite(s.length)) throw ModelError(who + ": length must be positive and finite");
    if (!positiveFinite(s.width)) throw ModelError(who + ": width must be positive and finite");
    if (s.nx < 2 || s.ny < 2 || s.nx > 64 || s.ny > 64) throw ModelError(who + ": grid nx, ny must be in 2..64");
    const ContactParams& p = s.params;
    if (!positiveFinite(p.stiffness)) throw ModelError(who + ": stiffness must be positive and finite");
    if (!nonNegativeFinite(p.damping)) throw ModelError(who + ": damping must be finite and >= 0");
    if (!positiveFinite(p.tangential_stiffness)) throw ModelError(who + ": tangential_stiffness must be positive and finite");
    if (!nonNegativeFinite(p.tangential_damping)) throw ModelError(who + ": tangential_damping must be finite and >= 0");
    if (!nonNegativeFinite(p.friction)) throw ModelError(who + ": friction must be finite and >= 0");
    if (!s.placement.R.allFinite() || !s.placement.p.allFinite()) throw ModelError(who + ": placement is not finite");
    Sole sole;
    sole.spec = s;
    sole.body = F.body;
    sole.sole_in_body = F.placement * s.placement;
    for (int iy = 0; iy < s.ny; ++iy) {
      for (int ix = 0; ix < s.nx; ++ix) {
        const double x = s.length * (static_cast<double>(ix) / (s.nx - 1) - 0.5);
        const double y = s.width * (static_cast<double>(iy) / (s.ny - 1) - 0.5);
        sole.points.emplace_back(x, y, 0.0);
      }
    }
    sole.first_point = npoints_;
    npoints_ += static_cast<int>(sole.points.size());
    soles_.push_back(std::move(sole));
  }
}

Vec3 ContactModel::effectiveStiffness(int s) const {
  const Sole& sole = soles_[s];
  double kx = 0.0, ky = 0.0;
  for (const Vec3& p : sole.points) {
    kx += sole.spec.params.stiffness * p.y() * p.y();  // roll: about x, lever y
    ky += sole.spec.params.stiffness * p.x() * p.x();  // pitch: about y, lever x
  }
  return Vec3(kx, ky, 0.0);
}

void ContactModel::compute(const Model& model, const Data& data, const Ground& ground, double t,
                           std::vector<ContactPointState>& points, bool update_anchors, std::vector<Force>& fext,
                           std::vector<SoleWrench>& out) const {
  (void)model;
  for (Force& f : fext) f = Force::Zero();
  Transform X_WG;
  Motion v_WG;
  ground.evaluate(t, X_WG, v_WG);
  const Mat3 RT = X_WG.R.transpose();
  // Positions enter as offsets from data.origin (the robot) and from the ground
  // frame's origin, never as world coordinates, so a scene 10 km from the world
  // origin gives the same forces.
  const Vec3 gap = data.origin - X_WG.p;  // robot reference point from the ground origin
  for (size_t s = 0; s < soles_.size(); ++s) {
    const Sole& sole = soles_[s];
    const ContactParams& P = sole.spec.params;
    const Transform& O = data.oMi[sole.body];
    const Vec3& rb = data.ri[sole.body];
    const Motion& V = data.v[sole.body];
    SoleWrench& w = out[s];
    w = SoleWrench();
    int touching = 0, sliding = 0;
    Vec3 cop_acc = Vec3::Zero();
    Force about_body;  // world axes about the body origin
    for (size_t k = 0; k < sole.points.size(); ++k) {
      ContactPointState& st = points[sole.first_point + static_cast<int>(k)];
      const Vec3 lever = O.R * sole.sole_in_body.actPoint(sole.points[k]);  // point - body origin
      const Vec3 pr = rb + lever;                                            // point - data.origin
      const Vec3 pg = gap + pr;                                              // point - ground origin
      const Vec3 pG = RT * pg;
      const double depth = -pG.z();
      if (depth <= 0.0) {
        if (update_anchors) st.status = PointContact::Lifted;
        continue;
      }
      // Velocity of the foot point relative to the ground point under it, ground axes.
      const Vec3 v_foot = V.lin() + V.ang().cross(pr);
      const Vec3 v_gnd = v_WG.lin() + v_WG.ang().cross(pg);
      const Vec3 vG = RT * (v_foot - v_gnd);
      double fn = P.stiffness * depth - P.damping * vG.z();
      if (fn <= 0.0) {  // no adhesion: the damper may not pull
        if (update_anchors) st.status = PointContact::Lifted;
        continue;
      }
      Vec3 anchor = st.anchor;
      if (st.status == PointContact::Lifted) anchor = Vec3(pG.x(), pG.y(), 0.0);  // touch-down
      // An elasto-plastic (Dahl-type) element: the anchor spring is the elastic
      // part, the anchor's motion the plastic slip. The spring's force may not
      // exceed the cone: if it would, the anchor is pulled along the spring's own
      // line towards the point until the spring carries exactly mu f_n, so a slip
      // only ever shortens the spring (it releases stored energy, never adds any).
      const double fmax = P.friction * fn;
      const double ex = pG.x() - anchor.x(), ey = pG.y() - anchor.y();  // spring elongation
      const double elong = std::sqrt(ex * ex + ey * ey);
      PointContact status = PointContact::Touching;
      if (P.tangential_stiffness * elong > fmax) {
        const double keep = fmax / (P.tangential_stiffness * elong);  // in [0, 1)
        anchor.x() = pG.x() - keep * ex;
        anchor.y() = pG.y() - keep * ey;
        status = PointContact::Sliding;
      }
      // The damper acts in parallel; the total is limited to the cone as well
      // (scaled back along its own direction). With the spring inside the cone,
      // that limit only takes away damper force: the element's power on the foot
      // stays <= 0 (docs/contact.md, "Friction element").
      Eigen::Vector2d ft(-P.tangential_stiffness * (pG.x() - anchor.x()) - P.tangential_damping * vG.x(),
                         -P.tangential_stiffness * (pG.y() - anchor.y()) - P.tangential_damping * vG.y());
      const double fnorm = ft.norm();
      if (fnorm > fmax) {
        ft *= fmax / fnorm;
        status = PointContact::Sliding;
      }
      if (update_anchors) {
        st.anchor = anchor;
        st.status = status;
      }
      const Vec3 fW = X_WG.R * Vec3(ft.x(), ft.y(), fn);
      const Force fp(lever.cross(fW), fW);
      fext[sole.body] += fp;
      about_body += fp;
      w.force_world += fW;
      w.normal_force += fn;
      cop_acc += fn * pr;
      ++touching;
      if (status == PointContact::Sliding) ++sliding;
    }
    w.wrench_body = about_body;
    w.wrench_world = Force(Vec3(about_body.ang() + O.p.cross(about_body.lin())), about_body.lin());
    w.points_in_contact = touching;
    if (touching == 0) {
      w.status = FootContact::Lifted;
    } else {
      w.status = touching < static_cast<int>(sole.points.size()) ? FootContact::Partial
                 : sliding > 0                                    ? FootContact::Sliding
                                                                  : FootContact::Touching;
      w.cop_world = data.origin + cop_acc / w.normal_force;
    }
  }
}

const char* pointContactName(PointContact c) {
  switch (c) {
    case PointContact::Lifted: return "lifted";
    case PointContact::Touching: return "touching";
    case PointContact::Sliding: return "sliding";
  }
  return "unknown";
}

const char* footContactName(FootContact c) {
  switch (c) {
    case FootContact::Lifted: return "lifted";
    case FootContact::Touching: return "touching";
    case FootContact::Sliding: return "sliding";
    case FootContact::Partial: return "partial";
  }
  return "unknown";
}

}  // namespace fulcrum::sim
