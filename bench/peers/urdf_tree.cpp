#include "bench/peers/urdf_tree.h"

#include <stdexcept>

#include <urdf_parser/urdf_parser.h>

#include "bench/peers/peer.h"

namespace fulcrum::peers {

namespace {

Transform toTransform(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  return Transform(Quat(w, x, y, z).normalized().toRotationMatrix(),
                   Vec3(p.position.x, p.position.y, p.position.z));
}

struct Acc {  // mass, first moment and inertia about the body origin
  double m = 0.0;
  Vec3 mc = Vec3::Zero();
  Mat3 Io = Mat3::Zero();
};

void addLinkInertia(const urdf::Link& link, const Transform& X_body_link, Acc& acc) {
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  const Transform Xi = X_body_link * toTransform(in.origin);  // inertial frame in the body
  Mat3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Mat3 Ib = Xi.R * I * Xi.R.transpose();
  const Vec3 c = Xi.p;
  acc.m += in.mass;
  acc.mc += in.mass * c;
  acc.Io += Ib + in.mass * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
}

void visit(const urdf::Link& link, int body, const Transform& X_body_link, std::vector<UrdfBody>& out,
           std::vector<Acc>& acc) {
  out[body].links.emplace_back(link.name, X_body_link);
  addLinkInertia(link, X_body_link, acc[body]);
  for (std::size_t k = 0; k < link.child_links.size(); ++k) {
    const urdf::Link& c = *link.child_links[k];
    const urdf::Joint& j = *c.parent_joint;
    const Transform X = X_body_link * toTransform(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::FIXED) {
      visit(c, body, X, out, acc);
      continue;
    }
    UrdfBody b;
    b.link = c.name;
    b.parent = body;
    b.joint = j.name;
    if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS)
      b.type = UrdfBody::Joint::Revolute;
    else if (j.type == urdf::Joint::PRISMATIC)
      b.type = UrdfBody::Joint::Prismatic;
    else
      throw std::runtime_error("joint '" + j.name + "': type not supported by the peer adapters");
    b.X_parent_joint = X;
    const Vec3 a(j.axis.x, j.axis.y, j.axis.z);
    if (a.norm() == 0.0) throw std::runtime_error("joint '" + j.name + "': zero axis");
    b.axis = a.normalized();
    out.push_back(b);
    acc.emplace_back();
    visit(c, static_cast<int>(out.size()) - 1, Transform::Identity(), out, acc);
  }
}

}  // namespace

std::vector<UrdfBody> readUrdfTree(const std::string& urdf_path) {
  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(readTextFile(urdf_path));
  if (!u || !u->getRoot()) throw std::runtime_error("urdfdom cannot parse " + urdf_path);
  std::vector<UrdfBody> out(1);
  std::vector<Acc> acc(1);
  out[0].link = u->getRoot()->name;
  visit(*u->getRoot(), 0, Transform::Identity(), out, acc);
  for (std::size_t b = 0; b < out.size(); ++b) {
    const Acc& a = acc[b];
    out[b].mass = a.m;
    if (a.m > 0.0) {
      const Vec3 c = a.mc / a.m;
      out[b].com = c;
      out[b].Ic = a.Io - a.m * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
    } else {
      out[b].Ic = a.Io;
    }
  }
  return out;
}

}  // namespace fulcrum::peers
