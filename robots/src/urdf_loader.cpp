#include "fulcrum/robots/urdf_loader.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

namespace fulcrum::robots {

namespace {

// Collects urdfdom's console_bridge messages so a parse failure can be reported
// in one line instead of being printed to the terminal.
class Collector : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors.empty()) errors += "; ";
      errors += text;
    }
  }
  std::string errors;
};

std::mutex& parserMutex() {
  static std::mutex m;
  return m;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

Vec3 toVec(const urdf::Vector3& v) { return Vec3(v.x, v.y, v.z); }

Transform toTransform(const urdf::Pose& p) {
  Quat q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  const double n = q.norm();
  if (std::isfinite(n) && n > 0.0) q.coeffs() /= n;
  return Transform(q.toRotationMatrix(), toVec(p.position));
}

bool finitePose(const urdf::Pose& p) {
  return std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.position.z) &&
         std::isfinite(p.rotation.x) && std::isfinite(p.rotation.y) && std::isfinite(p.rotation.z) &&
         std::isfinite(p.rotation.w);
}

// The link's inertia in its inertial frame (as written in the file) and that
// frame in the link frame; the builder checks it (inertia policy).
std::pair<Inertia, Transform> linkInertia(const urdf::Link& link, const std::string& src) {
  if (!link.inertial) return {Inertia::Zero(), Transform::Identity()};
  const urdf::Inertial& in = *link.inertial;
  if (!finitePose(in.origin))
    throw ModelError(src + ": link '" + link.name + "': inertial origin is not finite");
  Mat3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  return {Inertia(in.mass, Vec3::Zero(), I), toTransform(in.origin)};
}

JointType jointType(const urdf::Joint& j, const std::string& src) {
  switch (j.type) {
    case urdf::Joint::REVOLUTE: return JointType::Revolute;
    case urdf::Joint::CONTINUOUS: return JointType::Continuous;
    case urdf::Joint::PRISMATIC: return JointType::Prismatic;
    case urdf::Joint::FIXED: return JointType::Fixed;
    case urdf::Joint::FLOATING:
      throw ModelError(src + ": joint '" + j.name +
                       "': floating joints are not supported inside the tree (use a floating base instead)");
    case urdf::Joint::PLANAR: throw ModelError(src + ": joint '" + j.name + "': planar joints are not supported");
    default: break;
  }
  throw ModelError(src + ": joint '" + j.name + "': unknown joint type");
}

void addSubtree(ModelBuilder& b, const urdf::Link& link, const std::string& src, UrdfResult& out) {
  for (const auto& jp : link.child_joints) {
    const urdf::Joint& j = *jp;
    if (!finitePose(j.parent_to_joint_origin_transform))
      throw ModelError(src + ": joint '" + j.name + "': origin is not finite");
    ModelBuilder::JointSpec spec;
    spec.name = j.name;
    spec.type = jointType(j, src);
    spec.placement = toTransform(j.parent_to_joint_origin_transform);
    spec.axis = toVec(j.axis);
    if (spec.type != JointType::Fixed) {
      if (!spec.axis.allFinite()) throw ModelError(src + ": joint '" + j.name + "': axis is not finite");
      if (spec.axis.norm() < 1e-9) throw ModelError(src + ": joint '" + j.name + "': zero-length axis");
    }
    if (j.limits) {
      if (spec.type == JointType::Revolute || spec.type == JointType::Prismatic) {
        spec.limits.lower = j.limits->lower;
        spec.limits.upper = j.limits->upper;
      }
      spec.limits.velocity = j.limits->velocity;
      spec.limits.effort = j.limits->effort;
    }
    if (j.dynamics) spec.damping = j.dynamics->damping;
    if (j.mimic) {
      out.warnings.push_back(src + ": joint '" + j.name + "' mimics '" + j.mimic->joint_name +
                             "'; loaded as an independent joint");
    }
    urdf::LinkSharedPtr child_link;
    for (const auto& c : link.child_links)
      if (c && c->name == j.child_link_name) child_link = c;
    if (!child_link) throw ModelError(src + ": joint '" + j.name + "': child link '" + j.child_link_name + "' not found");
    try {
      const auto [inertia, frame] = linkInertia(*child_link, src);
      b.addLink(link.name, spec, child_link->name, inertia, frame);
    } catch (const ModelError& e) {
      const std::string w = e.what();
      if (w.rfind(src, 0) == 0) throw;
      throw ModelError(src + ": " + w);
    }
    addSubtree(b, *child_link, src, out);
  }
}

// The joint graph, read before urdfdom sees the text: a link that is the
// child of two joints, or joints that form a loop, are errors (urdfdom would
// keep one parent, or drop the links of a loop, and leak the loop's objects).
// Text that TinyXML cannot read is left to urdfdom's messages.
// urdfdom passes some messages that quote the input (e.g. a vector component it
// cannot parse) to console_bridge as the printf format: a '%' there is read as
// a conversion ("%n" writes through a garbage pointer; found by fuzz_urdf).
// No number, name or type in a URDF needs a '%'; mesh file names may be
// URL-escaped, and urdfdom does not parse them.
void refusePercent(const TiXmlElement* e, const std::string& src) {
  for (; e; e = e->NextSiblingElement()) {
    for (const TiXmlAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      if (std::string(a->Name()) == "filename") continue;
      if (std::string(a->Value()).find('%') != std::string::npos)
        throw ModelError(src + ": <" + escapeControlCharacters(e->Value()) + "> attribute '" +
                         escapeControlCharacters(a->Name()) + "' = '" + escapeControlCharacters(a->Value()) +
                         "' contains '%', which no URDF value needs (and urdfdom would read as a printf format)");
    }
    refusePercent(e->FirstChildElement(), src);
  }
}

void checkJointGraph(const std::string& xml, const std::string& src) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) return;
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return;
  refusePercent(doc.FirstChildElement(), src);
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // child -> (joint, parent link)
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const TiXmlElement* pe = j->FirstChildElement("parent");
    const TiXmlElement* ce = j->FirstChildElement("child");
    const char* parent = pe ? pe->Attribute("link") : nullptr;
    const char* child = ce ? ce->Attribute("link") : nullptr;
    if (!name || !parent || !child) continue;  // urdfdom names what is missing
    const auto [it, fresh] = parent_of.emplace(child, std::make_pair(std::string(name), std::string(parent)));
    if (!fresh)
      throw ModelError(src + ": link '" + std::string(child) + "' is the child of two joints ('" + it->second.first +
                       "' and '" + name + "'): the joints form a loop, a URDF must be a tree");
  }
  // Every link must reach a link without a parent joint; walking up from a
  // link of a loop comes back to it.
  for (const auto& start : parent_of) {
    std::string at = start.first;
    std::vector<std::string> joints;
    for (std::size_t n = 0; n <= parent_of.size(); ++n) {
      const auto it = parent_of.find(at);
      if (it == parent_of.end()) break;
      joints.push_back(it->second.first);
      at = it->second.second;
      if (at == start.first) {
        std::string list;
        for (const std::string& jn : joints) list += (list.empty() ? "'" : ", '") + jn + "'";
        throw ModelError(src + ": invalid URDF: no root link for link '" + start.first + "': the joints " + list +
                         " form a loop, a URDF must be a tree");
      }
    }
  }
}

// The pre-checks, then urdfdom's parse under the parser lock with its log
// collected: any logged error is a failure, named with the file.
urdf::ModelInterfaceSharedPtr parseChecked(const std::string& xml, const std::string& src) {
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos) throw ModelError(src + ": empty file");
  checkJointGraph(xml, src);
  urdf::ModelInterfaceSharedPtr urdf_model;
  std::string errors;
  {
    std::lock_guard<std::mutex> lock(parserMutex());
    Collector collector;
    console_bridge::useOutputHandler(&collector);
    try {
      urdf_model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      collector.errors += std::string(collector.errors.empty() ? "" : "; ") + e.what();
      urdf_model.reset();
    }
    console_bridge::restorePreviousOutputHandler();
    errors = collector.errors;
  }
  // TinyXML's words for a text without any XML element (the file is not empty).
  if (!urdf_model && trimmed(errors) == "Error document empty.") errors = "not an XML document (no element found)";
  // urdfdom logs some errors and still returns a model: a <mass>, <inertia>
  // or inertial <origin> it cannot parse drops the whole <inertial> (the link
  // would load massless). Any logged error is a failure.
  if (!urdf_model || !errors.empty()) {
    throw ModelError(src + ": invalid URDF: " + (errors.empty() ? std::string("parser failed") : trimmed(errors)));
  }
  return urdf_model;
}

}  // namespace

UrdfResult loadUrdfString(const std::string& xml, const std::string& src, const UrdfOptions& options) {
  const urdf::ModelInterfaceSharedPtr urdf_model = parseChecked(xml, src);
  const urdf::LinkConstSharedPtr root = urdf_model->getRoot();
  if (!root) throw ModelError(src + ": invalid URDF: no root link");
  // urdfdom accepts a link that is the child of two joints (a kinematic loop)
  // and keeps one parent; walking the tree would then meet that link twice.
  std::map<std::string, std::string> parent_joint;
  for (const auto& [jname, jp] : urdf_model->joints_) {
    if (!jp) continue;
    const auto [it, fresh] = parent_joint.emplace(jp->child_link_name, jname);
    if (!fresh) {
      throw ModelError(src + ": link '" + jp->child_link_name + "' is the child of two joints ('" + it->second +
                       "' and '" + jname + "'): the joints form a loop, a URDF must be a tree");
    }
  }

  UrdfResult out;
  ModelBuilder b(urdf_model->getName());
  try {
    const auto [inertia, frame] = linkInertia(*root, src);
    b.addRoot(root->name, inertia, frame, options.floating);
  } catch (const ModelError& e) {
    const std::string w = e.what();
    if (w.rfind(src, 0) == 0) throw;
    throw ModelError(src + ": " + w);
  }
  addSubtree(b, *root, src, out);
  b.setInertiaPolicy(options.inertiaPolicy());
  try {
    std::vector<std::string> warnings;
    out.model = b.build(&warnings);
    for (const std::string& w : warnings) out.warnings.push_back(src + ": " + w);
  } catch (const ModelError& e) {
    const std::string w = e.what();
    if (w.rfind(src, 0) == 0) throw;
    throw ModelError(src + ": " + w);
  }
  return out;
}

namespace {

// The shape of a <visual> or <collision> geometry as written (origin left
// identity); false for a kind urdfdom has no type for.
bool shapeOf(const urdf::Geometry& g, VisualShape& v) {
  switch (g.type) {
    case urdf::Geometry::BOX:
      v.kind = VisualShape::Kind::Box;
      v.size = toVec(static_cast<const urdf::Box&>(g).dim);
      return true;
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      v.kind = VisualShape::Kind::Cylinder;
      v.size = Vec3(c.radius, c.length, 0.0);
      return true;
    }
    case urdf::Geometry::SPHERE:
      v.kind = VisualShape::Kind::Sphere;
      v.size = Vec3(static_cast<const urdf::Sphere&>(g).radius, 0.0, 0.0);
      return true;
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(g);
      v.kind = VisualShape::Kind::Mesh;
      v.mesh_filename = m.filename;
      v.mesh_scale = toVec(m.scale);
      return true;
    }
    default: return false;
  }
}

}  // namespace

std::vector<LinkVisuals> loadUrdfVisuals(const std::string& xml, const std::string& src) {
  const urdf::ModelInterfaceSharedPtr urdf_model = parseChecked(xml, src);
  std::vector<LinkVisuals> out;
  // Links in name order (urdfdom keeps them in a map): deterministic output.
  for (const auto& [name, lp] : urdf_model->links_) {
    if (!lp) continue;
    LinkVisuals lv;
    lv.link = name;
    const auto [inertia, frame] = linkInertia(*lp, src);
    lv.mass = inertia.m;
    lv.inertial_frame = frame;
    lv.inertia = inertia.Ic;
    for (const auto& vp : lp->visual_array) {
      if (!vp || !vp->geometry) continue;
      if (!finitePose(vp->origin)) throw ModelError(src + ": link '" + name + "': visual origin is not finite");
      VisualShape v;
      if (!shapeOf(*vp->geometry, v)) continue;
      v.origin = toTransform(vp->origin);
      if (!v.size.allFinite() || !v.mesh_scale.allFinite())
        throw ModelError(src + ": link '" + name + "': visual geometry is not finite");
      urdf::MaterialSharedPtr mat = vp->material;
      if (!mat && !vp->material_name.empty()) mat = urdf_model->getMaterial(vp->material_name);
      if (mat) {
        const urdf::Color& c = mat->color;
        const double rgba[4] = {c.r, c.g, c.b, c.a};
        bool ok = true;
        for (double x : rgba) ok = ok && std::isfinite(x);
        // urdfdom's default colour is all zeros: a material with only a texture.
        if (ok && (c.r != 0 || c.g != 0 || c.b != 0 || c.a != 0)) {
          v.has_color = true;
          for (int k = 0; k < 4; ++k) v.rgba[k] = std::clamp(rgba[k], 0.0, 1.0);
        }
      }
      lv.shapes.push_back(std::move(v));
    }
    out.push_back(std::move(lv));
  }
  return out;
}

std::vector<LinkCollisions> loadUrdfCollisions(const std::string& xml, const std::string& src) {
  const urdf::ModelInterfaceSharedPtr urdf_model = parseChecked(xml, src);
  std::vector<LinkCollisions> out;
  // Links in name order (urdfdom keeps them in a map): deterministic output.
  for (const auto& [name, lp] : urdf_model->links_) {
    if (!lp) continue;
    LinkCollisions lc;
    lc.link = name;
    for (std::size_t i = 0; i < lp->collision_array.size(); ++i) {
      const urdf::CollisionSharedPtr& cp = lp->collision_array[i];
      if (!cp || !cp->geometry) continue;
      const std::string what = "link '" + name + "': collision[" + std::to_string(i) + "]";
      if (!finitePose(cp->origin)) throw ModelError(src + ": " + what + ": origin is not finite");
      CollisionShape c;
      c.index = static_cast<int>(i);
      if (!shapeOf(*cp->geometry, c.shape)) continue;
      c.shape.origin = toTransform(cp->origin);
      if (!c.shape.size.allFinite() || !c.shape.mesh_scale.allFinite())
        throw ModelError(src + ": " + what + ": geometry is not finite");
      lc.shapes.push_back(std::move(c));
    }
    out.push_back(std::move(lc));
  }
  return out;
}

UrdfResult loadUrdfFile(const std::string& path, const UrdfOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) && !ec) throw ModelError(path + ": cannot open file: no such file");
  if (std::filesystem::is_directory(path, ec)) throw ModelError(path + ": is a directory, not a URDF file");
  // A FIFO or a device would block or never end: only regular files.
  if (!std::filesystem::is_regular_file(path, ec)) throw ModelError(path + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path + ": cannot open file: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ModelError(path + ": cannot read file");
  return loadUrdfString(ss.str(), path, options);
}

}  // namespace fulcrum::robots
