#include "fulcrum/engine/model.h"
#include "fulcrum/engine/numbers.h"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace fulcrum {

const char* jointTypeName(JointType t) {
  switch (t) {
    case JointType::Fixed: return "fixed";
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
    case JointType::Free: return "floating";
  }
  return "unknown";
}

std::string formatNumber(double x) { return formatGeneral(x, 17); }

namespace {

std::string num(double x) { return formatNumber(x); }

bool finite(const Transform& X) { return X.R.allFinite() && X.p.allFinite(); }

// The checks of a joint's placement and axis, shared by the builder and the
// Model's setters; `what` names the joint in the message.
void checkPlacement(const Transform& X, const std::string& what) {
  if (!finite(X)) throw ModelError(what + ": origin is not finite");
  if (X.p.stableNorm() > 1e6) throw ModelError(what + ": absurd origin offset " + num(X.p.stableNorm()) + " m");
  const Mat3 RtR = X.R.transpose() * X.R;
  if ((RtR - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-9 || X.R.determinant() < 0.0)
    throw ModelError(what + ": origin rotation is not a rotation matrix");
}

void checkAxis(const Vec3& a, const std::string& what) {
  if (!a.allFinite()) throw ModelError(what + ": axis is not finite");
  if (a.norm() < 1e-9) throw ModelError(what + ": zero-length axis");
}

}  // namespace

std::string escapeControlCharacters(const std::string& s) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) out.append("\\x").append(1, hex[c >> 4]).append(1, hex[c & 15]);
    else out += ch;
  }
  return out;
}

void Model::updateDerived() {
  Model& m = *this;
  m.inertia_matrix.v_.clear();
  m.inertia_compact.v_.clear();
  m.axis_index.v_.assign(m.nb, -1);
  m.axis_sign.v_.assign(m.nb, 1.0);
  m.xtree_rot_identity.v_.assign(m.nb, false);
  m.subtree_mass.v_.assign(m.nb, 0.0);
  for (int b = 0; b < m.nb; ++b) {
    for (int k = 0; k < 3; ++k) {
      // Exactly +-e_k after normalisation (the other components are exactly zero).
      if (m.axis[b][(k + 1) % 3] == 0.0 && m.axis[b][(k + 2) % 3] == 0.0 && m.axis[b][k] != 0.0) {
        m.axis_index.v_[b] = k;
        m.axis_sign.v_[b] = m.axis[b][k] > 0 ? 1.0 : -1.0;
      }
    }
    m.xtree_rot_identity.v_[b] = m.Xtree[b].R == Mat3::Identity();
    m.subtree_mass.v_[b] = m.inertia[b].m;
    m.inertia_matrix.v_.push_back(m.inertia[b].matrix());
    SpatialInertia Y;
    Y.m = m.inertia[b].m;
    Y.h = m.inertia[b].m * m.inertia[b].c;
    Y.Io = m.inertia[b].aboutOrigin();
    m.inertia_compact.v_.push_back(Y);
  }
  for (int b = m.nb - 1; b >= 0; --b)
    if (m.parent[b] >= 0) m.subtree_mass.v_[m.parent[b]] += m.subtree_mass[b];

  m.total_mass_ = m.world_inertia_.m;
  for (int b = 0; b < m.nb; ++b) m.total_mass_ += m.inertia[b].m;
}

void Model::checkBody(int body, const char* what) const {
  if (body < 0 || body >= nb)
    throw ModelError(std::string(what) + ": body " + std::to_string(body) + " is not in [0, " + std::to_string(nb) +
                     ") (model '" + name + "')");
}

void Model::setBodyInertia(int body, const Inertia& I) {
  checkBody(body, "setBodyInertia");
  ModelBuilder::validateInertia(I, "model '" + name + "': body '" + body_names[body] + "'");
  inertia.v_[body] = I;
  updateDerived();
}

void Model::setWorldInertia(const Inertia& I) {
  if (I.m != 0.0 || !I.Ic.isZero(0.0) || !I.c.isZero(0.0))
    ModelBuilder::validateInertia(I, "model '" + name + "': the world-welded links");
  world_inertia_ = I;
  updateDerived();
}

void Model::setJointPlacement(int body, const Transform& X) {
  checkBody(body, "setJointPlacement");
  const std::string what = "model '" + name + "': joint placement of body '" + body_names[body] + "'";
  checkPlacement(X, what);
  if (jtype[body] == JointType::Free && !(X.R == Mat3::Identity() && X.p == Vec3::Zero()))
    throw ModelError(what + ": the free-flyer's joint frame is the world frame");
  Xtree.v_[body] = X;
  updateDerived();
}

void Model::setJointAxis(int body, const Vec3& a) {
  checkBody(body, "setJointAxis");
  const std::string what = "model '" + name + "': joint axis of body '" + body_names[body] + "'";
  if (jtype[body] == JointType::Free) throw ModelError(what + ": the free-flyer has no axis");
  checkAxis(a, what);
  axis.v_[body] = a.normalized();
  updateDerived();
}

int Model::jointIndex(const std::string& n) const {
  for (int j = 0; j < njoints; ++j)
    if (joint_names[j] == n) return j;
  return -1;
}
int Model::frameIndex(const std::string& n) const {
  for (int f = 0; f < static_cast<int>(frames.size()); ++f)
    if (frames[f].name == n) return f;
  return -1;
}
int Model::bodyIndex(const std::string& n) const {
  for (int b = 0; b < nb; ++b)
    if (body_names[b] == n) return b;
  return -1;
}
int Model::jointIndexOrThrow(const std::string& n) const {
  const int j = jointIndex(n);
  if (j < 0) throw ModelError("unknown joint '" + n + "' in model '" + name + "'");
  return j;
}
int Model::frameIndexOrThrow(const std::string& n) const {
  const int f = frameIndex(n);
  if (f < 0) throw ModelError("unknown frame '" + n + "' in model '" + name + "'");
  return f;
}

VecX Model::neutral() const {
  VecX q = VecX::Zero(nq);
  if (floating) q[3] = 1.0;
  return q;
}

ModelBuilder::ModelBuilder(std::string model_name) : name_(std::move(model_name)) {}

int ModelBuilder::linkId(const std::string& n) const {
  for (int i = 0; i < static_cast<int>(links_.size()); ++i)
    if (links_[i].name == n) return i;
  return -1;
}

namespace {

// What cannot be repaired: throws ModelError naming `what`.
void hardInertiaChecks(const Inertia& I, const std::string& what) {
  if (!std::isfinite(I.m)) throw ModelError(what + ": mass is not finite (" + num(I.m) + ")");
  if (I.m < 0.0) throw ModelError(what + ": negative mass " + num(I.m));
  if (I.m > 1e9) throw ModelError(what + ": absurd mass " + num(I.m) + " kg");
  if (!I.c.allFinite()) throw ModelError(what + ": centre of mass is not finite");
  if (I.c.stableNorm() > 1e6) throw ModelError(what + ": absurd centre of mass offset " + num(I.c.stableNorm()) + " m");
  if (!I.Ic.allFinite()) throw ModelError(what + ": inertia tensor is not finite");
  const double scale = std::max(1.0, I.Ic.cwiseAbs().maxCoeff());
  if ((I.Ic - I.Ic.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    throw ModelError(what + ": inertia tensor is not symmetric");
  if (I.Ic.cwiseAbs().maxCoeff() > 1e9) throw ModelError(what + ": absurd inertia tensor entries");
}

std::string triple(const Vec3& e) {
  std::string s = "(";
  s += num(e[0]);
  s += ", ";
  s += num(e[1]);
  s += ", ";
  s += num(e[2]);
  s += ")";
  return s;
}

}  // namespace

Inertia ModelBuilder::checkInertia(const Inertia& I, const std::string& what, const InertiaPolicy& policy,
                                   std::vector<std::string>* warnings, double scale) {
  hardInertiaChecks(I, what);
  const Mat3 Is = 0.5 * (I.Ic + I.Ic.transpose());
  Eigen::SelfAdjointEigenSolver<Mat3> es(Is);
  const Vec3 e = es.eigenvalues();  // ascending
  const double own = e.cwiseAbs().maxCoeff();
  const double big = std::max(scale, own);
  const auto report = [&](const std::string& msg, bool repair_requested) {
    if (policy.strict_inertia && !repair_requested) throw ModelError(msg);
    if (warnings) warnings->push_back(msg);
  };
  Vec3 f = e;
  bool changed = false;
  // Negative principal moments: round-off (silent, unchanged), small (treated
  // as 0, warning) or clear (error).
  if (e[0] < -InertiaPolicy::kRoundOffNegative * std::max(1e-12, own)) {
    const double tol = InertiaPolicy::kNegativeMomentTolerance * big;
    const std::string of = std::string(scale > 0.0 ? "the largest principal moment in the model " : "its largest principal moment ") + num(big);
    if (e[0] < -tol) {
      throw ModelError(what + ": inertia tensor is not positive semi-definite (smallest principal moment " + num(e[0]) +
                       ", below the tolerance -" + num(tol) + " = -1e-06 x " + of + ")");
    }
    for (int k = 0; k < 3; ++k) f[k] = std::max(0.0, f[k]);
    report(what + ": principal moment of inertia " + num(e[0]) + " is negative (principal moments " + triple(e) +
               "), within the tolerance -" + num(tol) + " = -1e-06 x " + of + ": treated as 0",
           false);
    changed = true;
  }
  // Triangle inequality of principal moments (f ascending, all >= 0 to round-off):
  // only f0 + f1 >= f2 can fail.
  const double tri = InertiaPolicy::kRoundOffTriangle * std::max(1e-12, own);
  if (f[0] + f[1] < f[2] - tri) {
    const std::string msg = what + ": principal moments of inertia " + triple(f) + " violate the triangle inequality (" +
                            num(f[0]) + " + " + num(f[1]) + " < " + num(f[2]) + ")";
    if (policy.balance_inertia) {
      const double mean = (f[0] + f[1] + f[2]) / 3.0;
      report(msg + ": balanced to their mean " + num(mean) + " (balance_inertia)", true);
      return Inertia(I.m, I.c, mean * Mat3::Identity());
    }
    report(msg, false);
  }
  if (!changed) return I;
  return Inertia(I.m, I.c, es.eigenvectors() * f.asDiagonal() * es.eigenvectors().transpose());
}

void ModelBuilder::validateInertia(const Inertia& I, const std::string& what) {
  InertiaPolicy strict;
  strict.strict_inertia = true;
  checkInertia(I, what, strict, nullptr);
}

int ModelBuilder::addRoot(const std::string& link_name, const Inertia& inertia, bool floating) {
  return addRoot(link_name, inertia, Transform::Identity(), floating);
}

int ModelBuilder::addRoot(const std::string& link_name, const Inertia& inertia, const Transform& inertial_frame,
                          bool floating) {
  if (has_root_) throw ModelError("model '" + name_ + "': root link already set, cannot add root '" + link_name + "'");
  if (link_name.empty()) throw ModelError("model '" + name_ + "': root link has an empty name");
  has_root_ = true;
  floating_ = floating;
  Link l;
  l.name = link_name;
  l.parent = -1;
  l.joint.name = floating ? "root_joint" : "";
  l.joint.type = floating ? JointType::Free : JointType::Fixed;
  l.inertia = inertia;
  l.inertial_frame = inertial_frame;
  links_.insert(links_.begin(), l);
  return 0;
}

int ModelBuilder::addLink(const std::string& parent_link, const JointSpec& joint, const std::string& link_name,
                          const Inertia& inertia) {
  return addLink(parent_link, joint, link_name, inertia, Transform::Identity());
}

int ModelBuilder::addLink(const std::string& parent_link, const JointSpec& joint, const std::string& link_name,
                          const Inertia& inertia, const Transform& inertial_frame) {
  if (link_name.empty()) throw ModelError("joint '" + joint.name + "': child link has an empty name");
  if (joint.name.empty()) throw ModelError("link '" + link_name + "': its parent joint has an empty name");
  const int p = linkId(parent_link);
  if (p < 0) throw ModelError("joint '" + joint.name + "': unknown parent link '" + parent_link + "'");
  if (linkId(link_name) >= 0) throw ModelError("duplicate link name '" + link_name + "'");
  for (const Link& l : links_)
    if (l.parent >= 0 && l.joint.name == joint.name) throw ModelError("duplicate joint name '" + joint.name + "'");
  if (joint.type == JointType::Free) throw ModelError("joint '" + joint.name + "': only the root may be floating");
  Link l;
  l.name = link_name;
  l.parent = p;
  l.joint = joint;
  l.inertia = inertia;
  l.inertial_frame = inertial_frame;
  links_.push_back(l);
  return static_cast<int>(links_.size()) - 1;
}

void ModelBuilder::addFrame(const std::string& frame_name, const std::string& link_name, const Transform& placement) {
  const int l = linkId(link_name);
  if (l < 0) throw ModelError("frame '" + frame_name + "': unknown link '" + link_name + "'");
  if (linkId(frame_name) >= 0) throw ModelError("frame '" + frame_name + "' has the name of a link");
  for (const ExtraFrame& f : extra_frames_)
    if (f.name == frame_name) throw ModelError("duplicate frame name '" + frame_name + "'");
  if (!finite(placement)) throw ModelError("frame '" + frame_name + "': placement is not finite");
  extra_frames_.push_back({frame_name, l, placement});
}

namespace {

// Bodies whose joint moves no inertia about its axis at EVERY configuration,
// so that M is singular everywhere (armature excluded). What is provable cheaply:
//  - prismatic: the subtree's mass is zero (M_kk = subtree mass, for all q);
//  - revolute: the subtree's inertia about the joint axis line is zero at q = 0
//    AND stays so: either every body of the subtree has no mass and no
//    rotational inertia, or every joint below keeps that line in place
//    (revolute about the same line, prismatic along it), so that the subtree's
//    inertia about the line does not depend on q;
//  - free-flyer: the whole robot has no mass and no inertia, or it is a single
//    body whose spatial inertia is singular.
// Anything else (e.g. mass on the axis at q = 0 only, or a massless link
// between two coaxial joints) is left to ABA, which names the joint at run time.
std::vector<int> masslessBodies(const Model& m) {
  std::vector<int> out;
  const double thr = 1e-14 * std::max(1.0, m.totalMass());
  const auto zero = [&](int b) { return m.inertia[b].m <= thr && m.inertia[b].Ic.cwiseAbs().maxCoeff() <= thr; };
  std::vector<Transform> X(m.nb);  // body pose in body b's frame at q = 0
  for (int b = 0; b < m.nb; ++b) {
    const int end = m.subtree_end[b];
    const bool arm = m.jtype[b] != JointType::Free && m.armature[m.v_idx[b]] > 0.0;
    if (arm) continue;
    bool all_zero = true;
    for (int c = b; c < end; ++c) all_zero = all_zero && zero(c);
    if (m.jtype[b] == JointType::Free) {
      bool singular = all_zero;
      if (!singular && m.nb == 1) {
        Eigen::SelfAdjointEigenSolver<Mat6> es(m.inertia[0].matrix(), Eigen::EigenvaluesOnly);
        singular = es.eigenvalues().minCoeff() <= thr;
      }
      if (singular) out.push_back(b);
      continue;
    }
    if (m.jtype[b] == JointType::Prismatic) {
      if (m.subtree_mass[b] <= thr) out.push_back(b);
      continue;
    }
    // Revolute / continuous about the line through the body origin along a.
    const Vec3& a = m.axis[b];
    Inertia sub = m.inertia[b];
    bool invariant = true;
    X[b] = Transform::Identity();
    for (int c = b + 1; c < end; ++c) {
      X[c] = X[m.parent[c]] * m.Xtree[c];
      sub = sub + m.inertia[c].transformed(X[c]);
      const Vec3 ac = X[c].R * m.axis[c];
      const bool parallel = ac.cross(a).norm() <= 1e-9;
      const bool on_line = X[c].p.cross(a).norm() <= 1e-9 * (1.0 + X[c].p.norm());
      if (!(parallel && (m.jtype[c] == JointType::Prismatic || on_line))) invariant = false;
    }
    if (!(all_zero || invariant)) continue;
    if (a.dot(sub.aboutOrigin() * a) <= thr) out.push_back(b);
  }
  return out;
}

}  // namespace

Model ModelBuilder::build(std::vector<std::string>* warnings) const {
  if (!has_root_) throw ModelError("model '" + name_ + "' has no root link");
  const InertiaPolicy& P = policy_;
  if (!std::isfinite(P.massless_armature) || P.massless_armature < 0.0)
    throw ModelError("model '" + name_ + "': massless_armature must be finite and non-negative, got " +
                     num(P.massless_armature));
  if (P.weld_massless && P.massless_armature > 0.0)
    throw ModelError("model '" + name_ + "': weld_massless and massless_armature exclude each other");
  const int nl = static_cast<int>(links_.size());

  // Inertias: what cannot be repaired first, then the policy with the model's
  // largest principal moment as the scale of the negative-moment tolerance.
  double scale = 0.0;
  for (const Link& l : links_) {
    hardInertiaChecks(l.inertia, "link '" + l.name + "'");
    if (!finite(l.inertial_frame)) throw ModelError("link '" + l.name + "': inertial origin is not finite");
    Eigen::SelfAdjointEigenSolver<Mat3> es(Mat3(0.5 * (l.inertia.Ic + l.inertia.Ic.transpose())), Eigen::EigenvaluesOnly);
    scale = std::max(scale, es.eigenvalues().cwiseAbs().maxCoeff());
  }
  std::vector<Link> links = links_;
  for (Link& l : links) {
    l.inertia = checkInertia(l.inertia, "link '" + l.name + "'", P, warnings, scale).transformed(l.inertial_frame);
    l.inertial_frame = Transform::Identity();
  }

  // Joints.
  for (const Link& l : links) {
    if (l.parent < 0) continue;
    const JointSpec& j = l.joint;
    const std::string jn = "joint '" + j.name + "'";
    checkPlacement(j.placement, jn);
    if (j.type != JointType::Fixed) {
      checkAxis(j.axis, jn);
      if (std::isnan(j.limits.lower) || std::isnan(j.limits.upper) || std::isnan(j.limits.velocity) ||
          std::isnan(j.limits.effort))
        throw ModelError(jn + ": limit is NaN");
      if (j.limits.lower > j.limits.upper)
        throw ModelError(jn + ": lower limit " + num(j.limits.lower) + " exceeds upper limit " + num(j.limits.upper));
      if (j.limits.velocity < 0.0) throw ModelError(jn + ": negative velocity limit " + num(j.limits.velocity));
      if (j.limits.effort < 0.0) throw ModelError(jn + ": negative effort limit " + num(j.limits.effort));
      if (!std::isfinite(j.damping) || j.damping < 0.0)
        throw ModelError(jn + ": damping must be finite and non-negative, got " + num(j.damping));
      if (!std::isfinite(j.armature) || j.armature < 0.0)
        throw ModelError(jn + ": armature must be finite and non-negative, got " + num(j.armature));
    }
  }

  // Joints that move no inertia (singular M at every configuration): a
  // warning, or welded / given armature on request. Welding can make a parent
  // joint rigidly carry only on-axis mass: repeat until none is left.
  Model m = assemble(links);
  for (int round = 0; round <= nl; ++round) {
    const std::vector<int> bad = masslessBodies(m);
    if (bad.empty()) break;
    bool rebuilt = false;
    for (int b : bad) {
      const bool free = m.jtype[b] == JointType::Free;
      const std::string jn =
          free ? std::string("root_joint (free-flyer)") : "joint '" + m.joint_names[b - (floating_ ? 1 : 0)] + "'";
      const std::string what = jn + " moves a subtree (from link '" + m.body_names[b] +
                               "') with no mass or inertia about its axis and no armature";
      const int l = linkId(m.body_names[b]);
      if (!free && P.weld_massless) {
        links[l].joint.type = JointType::Fixed;
        if (warnings) warnings->push_back(what + ": welded (weld_massless); its links stay frames");
        rebuilt = true;
      } else if (!free && P.massless_armature > 0.0) {
        links[l].joint.armature = P.massless_armature;
        if (warnings) warnings->push_back(what + ": given armature " + num(P.massless_armature) + " (massless_armature)");
        rebuilt = true;
      } else {
        const std::string msg =
            what + ": the mass matrix is singular at every configuration (aba and crba-based solves fail on it)" +
            (free ? std::string() : "; weld the joint (weld_massless), give it armature (massless_armature) or add mass");
        if (P.strict_inertia) throw ModelError(msg);
        if (warnings) warnings->push_back(msg);
      }
    }
    if (!rebuilt) break;
    m = assemble(links);
  }
  return m;
}

Model ModelBuilder::assemble(const std::vector<Link>& links) const {
  const int nl = static_cast<int>(links.size());

  // Children lists in insertion order, then depth-first order from the root.
  std::vector<std::vector<int>> children(nl);
  for (int i = 1; i < nl; ++i) children[links[i].parent].push_back(i);
  std::vector<int> order;
  order.reserve(nl);
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    order.push_back(l);
    for (auto it = children[l].rbegin(); it != children[l].rend(); ++it) stack.push_back(*it);
  }

  Model m;
  m.name = name_;
  m.floating = floating_;
  m.gravity = gravity_;
  if (!gravity_.allFinite()) throw ModelError("model '" + name_ + "': gravity is not finite");

  // Assign bodies: each link gets (body, placement of link frame in body frame).
  std::vector<int> link_body(nl, -1);
  std::vector<Transform> link_in_body(nl);
  for (int l : order) {
    const Link& L = links[l];
    if (L.parent < 0) {
      if (floating_) {
        link_body[l] = 0;
        m.parent.v_.push_back(-1);
        m.jtype.v_.push_back(JointType::Free);
        m.Xtree.v_.push_back(Transform::Identity());
        m.axis.v_.push_back(Vec3::Zero());
        m.body_names.push_back(L.name);
        m.inertia.v_.push_back(Inertia::Zero());
      }
      continue;
    }
    const int pb = link_body[L.parent];
    const Transform X = link_in_body[L.parent] * L.joint.placement;
    if (L.joint.type == JointType::Fixed) {
      link_body[l] = pb;
      link_in_body[l] = X;
      continue;
    }
    const int b = static_cast<int>(m.parent.size());
    link_body[l] = b;
    m.parent.v_.push_back(pb);
    m.jtype.v_.push_back(L.joint.type);
    m.Xtree.v_.push_back(X);
    m.axis.v_.push_back(L.joint.axis.normalized());
    m.body_names.push_back(L.name);
    m.inertia.v_.push_back(Inertia::Zero());
    m.joint_names.push_back(L.joint.name);
    m.joint_types.push_back(L.joint.type);
    m.limits.push_back(L.joint.limits);
    m.joint_body.v_.push_back(b);
  }
  m.nb = static_cast<int>(m.parent.size());
  m.njoints = static_cast<int>(m.joint_names.size());

  // Body inertias: weld every link's inertia into its body's frame.
  for (int l : order) {
    const Inertia Il = links[l].inertia.transformed(link_in_body[l]);
    if (link_body[l] < 0) {
      m.world_inertia_ = m.world_inertia_ + Il;
    } else {
      m.inertia.v_[link_body[l]] = m.inertia[link_body[l]] + Il;
    }
  }

  // Indices.
  m.q_idx.v_.resize(m.nb);
  m.v_idx.v_.resize(m.nb);
  int iq = 0, iv = 0;
  for (int b = 0; b < m.nb; ++b) {
    m.q_idx.v_[b] = iq;
    m.v_idx.v_[b] = iv;
    if (m.jtype[b] == JointType::Free) {
      iq += 7;
      iv += 6;
    } else {
      iq += 1;
      iv += 1;
    }
  }
  m.nq = iq;
  m.nv = iv;

  m.subtree_end.v_.resize(m.nb);
  for (int b = 0; b < m.nb; ++b) m.subtree_end.v_[b] = b + 1;
  for (int b = m.nb - 1; b >= 0; --b)
    if (m.parent[b] >= 0) m.subtree_end.v_[m.parent[b]] = std::max(m.subtree_end[m.parent[b]], m.subtree_end[b]);

  m.armature.assign(m.nv, 0.0);
  m.damping.assign(m.nv, 0.0);
  m.dof_parent.v_.assign(m.nv, -1);
  for (int b = 0; b < m.nb; ++b) {
    if (m.jtype[b] == JointType::Free) {
      for (int k = 1; k < 6; ++k) m.dof_parent.v_[m.v_idx[b] + k] = m.v_idx[b] + k - 1;
    } else {
      const int p = m.parent[b];
      m.dof_parent.v_[m.v_idx[b]] = p < 0 ? -1 : (m.jtype[p] == JointType::Free ? m.v_idx[p] + 5 : m.v_idx[p]);
    }
  }
  for (int l = 1; l < nl; ++l) {
    const Link& L = links[l];
    if (L.joint.type == JointType::Fixed) continue;
    const int b = link_body[l];
    m.armature[m.v_idx[b]] = L.joint.armature;
    m.damping[m.v_idx[b]] = L.joint.damping;
  }

  // Frames: every link in depth-first order, then the extra frames.
  for (int l : order) m.frames.push_back({links[l].name, link_body[l], link_in_body[l], Frame::Kind::Link});
  for (const ExtraFrame& f : extra_frames_)
    m.frames.push_back({f.name, link_body[f.link], link_in_body[f.link] * f.placement, Frame::Kind::Extra});

  m.updateDerived();

  return m;
}

namespace {
const char* const kBaseQName[] = {"base position x",   "base position y",   "base position z",  "base quaternion w",
                                  "base quaternion x", "base quaternion y", "base quaternion z"};
const char* const kBaseVName[] = {"base angular velocity x", "base angular velocity y", "base angular velocity z",
                                  "base linear velocity x",  "base linear velocity y",  "base linear velocity z"};
const char* const kBaseQSignal[] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
const char* const kBaseVSignal[] = {"wx", "wy", "wz", "vx", "vy", "vz"};
}  // namespace

std::string Model::coordinateName(int k, bool velocity) const {
  if (floating && k >= 0 && k < (velocity ? 6 : 7)) return velocity ? kBaseVName[k] : kBaseQName[k];
  for (int j = 0; j < njoints; ++j)
    if ((velocity ? jointV(j) : jointQ(j)) == k) return "joint '" + joint_names[j] + "'";
  return "index " + std::to_string(k);
}

std::string Model::coordinateSignal(int k, bool velocity) const {
  const std::string prefix = velocity ? "v." : "q.";
  if (floating && k >= 0 && k < (velocity ? 6 : 7)) return prefix + "base." + (velocity ? kBaseVSignal[k] : kBaseQSignal[k]);
  for (int j = 0; j < njoints; ++j)
    if ((velocity ? jointV(j) : jointQ(j)) == k) return prefix + joint_names[j];
  return prefix + std::to_string(k);
}

}  // namespace fulcrum
