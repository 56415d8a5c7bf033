#include "fulcrum/sim/contact.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "fulcrum/engine/kinematics.h"

namespace fulcrum::sim {

namespace {

bool positiveFinite(double x) { return std::isfinite(x) && x > 0.0; }
bool nonNegativeFinite(double x) { return std::isfinite(x) && x >= 0.0; }

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

void checkParams(const std::string& who, const ContactParams& p) {
  if (!positiveFinite(p.stiffness)) throw ModelError(who + ": stiffness must be positive and finite");
  if (!nonNegativeFinite(p.damping)) throw ModelError(who + ": damping must be finite and >= 0");
  if (!positiveFinite(p.tangential_stiffness)) throw ModelError(who + ": tangential_stiffness must be positive and finite");
  if (!nonNegativeFinite(p.tangential_damping)) throw ModelError(who + ": tangential_damping must be finite and >= 0");
  if (!nonNegativeFinite(p.friction)) throw ModelError(who + ": friction must be finite and >= 0");
}

// Checks a geometry's dimensions; sets its slot count and bounding sphere.
void resolveShape(const std::string& who, Geometry& g) {
  const GeometrySpec& s = g.spec;
  auto positive = [&](double x, const char* what) {
    if (!positiveFinite(x)) throw ModelError(who + ": " + what + " must be positive and finite, got " + num(x));
  };
  switch (s.kind) {
    case GeometryKind::Sphere:
      positive(s.radius, "radius");
      g.npoints = 1;
      g.bound_radius = s.radius;
      break;
    case GeometryKind::Capsule:
      positive(s.radius, "radius");
      if (!nonNegativeFinite(s.length)) throw ModelError(who + ": length must be finite and >= 0, got " + num(s.length));
      g.npoints = 2;
      g.bound_radius = s.radius + 0.5 * s.length;
      break;
    case GeometryKind::Cylinder:
      positive(s.radius, "radius");
      positive(s.length, "length");
      g.npoints = 6;
      g.bound_radius = std::hypot(s.radius, 0.5 * s.length);
      break;
    case GeometryKind::Box:
      for (int k = 0; k < 3; ++k) positive(s.size[k], k == 0 ? "size x" : k == 1 ? "size y" : "size z");
      g.npoints = 8;
      g.bound_radius = 0.5 * s.size.norm();
      break;
    case GeometryKind::Convex: {
      const std::vector<Vec3>& v = s.vertices;
      if (v.size() < 4)
        throw ModelError(who + ": a convex hull needs 4 or more vertices not on one plane (" + std::to_string(v.size()) +
                         " given)");
      for (const Vec3& x : v)
        if (!x.allFinite()) throw ModelError(who + ": a vertex is not finite");
      // Four points not on one plane: the largest tetrahedron through the first
      // vertex, the farthest from it, and so on, has a volume above round-off.
      double extent = 0.0;
      std::size_t i1 = 0, i2 = 0, i3 = 0;
      for (std::size_t k = 0; k < v.size(); ++k)
        if ((v[k] - v[0]).norm() > extent) extent = (v[k] - v[0]).norm(), i1 = k;
      double area = 0.0;
      for (std::size_t k = 0; k < v.size(); ++k) {
        const double a = (v[i1] - v[0]).cross(v[k] - v[0]).norm();
        if (a > area) area = a, i2 = k;
      }
      double volume = 0.0;
      const Vec3 nrm = (v[i1] - v[0]).cross(v[i2] - v[0]);
      for (std::size_t k = 0; k < v.size(); ++k) {
        const double vol = std::abs(nrm.dot(v[k] - v[0]));
        if (vol > volume) volume = vol, i3 = k;
      }
      (void)i3;
      if (!(volume > 1e-9 * extent * extent * extent))
        throw ModelError(who + ": a convex hull needs 4 or more vertices not on one plane (" + std::to_string(v.size()) +
                         " given, all on one plane or line)");
      Vec3 lo = v[0], hi = v[0];
      for (const Vec3& x : v) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
      g.bound_center = 0.5 * (lo + hi);
      for (const Vec3& x : v) g.bound_radius = std::max(g.bound_radius, (x - g.bound_center).norm());
      g.npoints = static_cast<int>(v.size());
      break;
    }
    default: throw ModelError(who + ": unknown geometry kind");
  }
}

}  // namespace

const char* geometryKindName(GeometryKind k) {
  switch (k) {
    case GeometryKind::Sphere: return "sphere";
    case GeometryKind::Capsule: return "capsule";
    case GeometryKind::Cylinder: return "cylinder";
    case GeometryKind::Box: return "box";
    case GeometryKind::Convex: return "convex";
  }
  return "unknown";
}

ContactModel::ContactModel(const Model& model, const std::vector<SoleSpec>& specs,
                           const std::vector<GeometrySpec>& geometries) {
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
  for (const GeometrySpec& s : geometries) {
    const std::string who = "geometry '" + s.name + "'";
    for (const Geometry& o : geometries_)
      if (o.spec.name == s.name) throw ModelError("duplicate geometry name '" + s.name + "'");
    const int f = model.frameIndex(s.frame);
    if (f < 0) throw ModelError(who + ": unknown frame '" + s.frame + "' in model '" + model.name + "'");
    const Frame& F = model.frames[f];
    if (F.body < 0) throw ModelError(who + ": frame '" + s.frame + "' is welded to the world, it cannot touch the ground");
    if (!s.placement.R.allFinite() || !s.placement.p.allFinite()) throw ModelError(who + ": placement is not finite");
    checkParams(who, s.params);
    Geometry g;
    g.spec = s;
    g.body = F.body;
    g.in_body = F.placement * s.placement;
    resolveShape(who, g);
    g.first_point = npoints_ + ngeom_points_;
    ngeom_points_ += g.npoints;
    geometries_.push_back(std::move(g));
  }
}

void ContactModel::computeGeometry(const Model& model, const Data& data, const Ground& ground, double t, double dt,
                                   std::vector<ContactPointState>& points, bool update_anchors, std::vector<Force>& fext,
                                   std::vector<GeometryContact>& out) const {
  (void)model;
  if (geometries_.empty()) return;
  Transform X_WG;
  Motion v_WG;
  ground.evaluate(t, X_WG, v_WG);
  const Mat3 RT = X_WG.R.transpose();
  const Vec3 n = X_WG.R.col(2);           // the ground's normal, world
  const Vec3 gap = data.origin - X_WG.p;  // as compute(): offsets, never world coordinates
  const double c120 = -0.5, s120 = 0.86602540378443865;
  for (const Geometry& g : geometries_) {
    const Transform& O = data.oMi[g.body];
    const Vec3& rb = data.ri[g.body];
    const Motion& V = data.v[g.body];
    const Mat3 R = O.R * g.in_body.R;          // geometry axes, world
    const Vec3 rg = rb + O.R * g.in_body.p;    // geometry origin - data.origin
    // Broad phase: the bounding sphere clear of the ground touches nothing.
    const double clearance = n.dot(gap + rg + R * g.bound_center) - g.bound_radius;
    const bool near = clearance <= 0.0;
    for (int k = 0; k < g.npoints; ++k) {
      ContactPointState& st = points[static_cast<std::size_t>(g.first_point + k)];
      GeometryContact& gc = out[static_cast<std::size_t>(g.first_point - npoints_ + k)];
      gc = GeometryContact();
      Vec3 q;  // the slot's deepest point - data.origin
      if (near) {
        switch (g.spec.kind) {
          case GeometryKind::Sphere: q = rg - g.spec.radius * n; break;
          case GeometryKind::Capsule:
            q = rg + (k == 0 ? -0.5 : 0.5) * g.spec.length * R.col(2) - g.spec.radius * n;
            break;
          case GeometryKind::Cylinder: {
            const Vec3 a = R.col(2);
            const Vec3 w = n - n.dot(a) * a;  // the normal across the axis
            const double wn = w.norm();
            const Vec3 d0 = wn > 1e-12 ? Vec3(-w / wn) : Vec3(R.col(0));  // towards the ground, across the axis
            const Vec3 ad = a.cross(d0);
            const int j = k % 3;
            const Vec3 d = j == 0 ? d0 : j == 1 ? Vec3(c120 * d0 + s120 * ad) : Vec3(c120 * d0 - s120 * ad);
            q = rg + (k < 3 ? -0.5 : 0.5) * g.spec.length * a + g.spec.radius * d;
            break;
          }
          case GeometryKind::Box: {
            const Vec3 corner(((k & 1) ? 0.5 : -0.5) * g.spec.size.x(), ((k & 2) ? 0.5 : -0.5) * g.spec.size.y(),
                              ((k & 4) ? 0.5 : -0.5) * g.spec.size.z());
            q = rg + R * corner;
            break;
          }
          case GeometryKind::Convex: q = rg + R * g.spec.vertices[static_cast<std::size_t>(k)]; break;
        }
      }
      const double depth = near ? -n.dot(gap + q) : 0.0;
      if (!(depth > 0.0)) {
        if (update_anchors) st = ContactPointState();
        continue;
      }
      const Vec3 pc = q + depth * n;  // the contact point: on the ground surface
      const Vec3 v_body = V.lin() + V.ang().cross(pc);
      const Vec3 v_gnd = v_WG.lin() + v_WG.ang().cross(gap + pc);
      const Vec3 vG = RT * (v_body - v_gnd);
      const ContactParams& P = g.spec.params;
      const double fn = P.stiffness * depth - P.damping * vG.z();
      if (fn <= 0.0) {  // no adhesion
        if (update_anchors) st = ContactPointState();
        continue;
      }
      // The elasto-plastic element (ground axes, tangential): the elongation
      // grows with the slip of the body at the contact point and is shortened
      // along its own line to the cone.
      const double fmax = P.friction * fn;
      double ex = 0.0, ey = 0.0;
      if (st.status != PointContact::Lifted) ex = st.anchor.x(), ey = st.anchor.y();
      ex += dt * vG.x();
      ey += dt * vG.y();
      PointContact status = PointContact::Touching;
      const double elong = std::sqrt(ex * ex + ey * ey);
      if (P.tangential_stiffness * elong > fmax) {
        const double keep = fmax / (P.tangential_stiffness * elong);
        ex *= keep;
        ey *= keep;
        status = PointContact::Sliding;
      }
      double fx = -P.tangential_stiffness * ex - P.tangential_damping * vG.x();
      double fy = -P.tangential_stiffness * ey - P.tangential_damping * vG.y();
      const double fnorm = std::sqrt(fx * fx + fy * fy);
      if (fnorm > fmax) {
        fx *= fmax / fnorm;
        fy *= fmax / fnorm;
        status = PointContact::Sliding;
      }
      if (update_anchors) {
        st.anchor = Vec3(ex, ey, 0.0);
        st.status = status;
      }
      const Vec3 fW = X_WG.R * Vec3(fx, fy, fn);
      fext[static_cast<std::size_t>(g.body)] += Force((pc - rb).cross(fW), fW);
      gc.point = data.origin + pc;
      gc.normal = n;
      gc.force = fW;
      gc.depth = depth;
      gc.status = status;
    }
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
