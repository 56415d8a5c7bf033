// Penalty spring-damper foot contact (the paper's compliant sole).
//
// Each sole is a rectangle in a sole frame attached to a body (sole frame origin
// at the sole centre, z_S pointing out of the foot into the ground's normal
// direction when standing, i.e. the sole plane is z_S = 0 and the foot is on
// the +z_S side). A grid of nx x ny contact points covers the rectangle
// (corners included). For each point, with the ground plane z_G = 0:
//   depth d = -z_G(point), rate dd = -zdot_G (relative to the moving ground)
//   normal force  fn = max(0, k d + c dd)     when d > 0 (never pulls)
//   tangential    ft = -kt (x_t - anchor) - ct v_t, limited by |ft| <= mu fn;
//                 on slip the anchor moves so the spring alone gives mu fn.
// The anchor is part of the simulation state (it is what makes stick possible).
//
// Effective rotational stiffness of a sole (used by the torque controllers as
// k_e): for a small rotation theta about the sole's y axis through its centre,
// a point at x_i sinks by x_i theta, so the restoring torque is
//   k_e,pitch = sum_i k x_i^2,  k_e,roll = sum_i k y_i^2,
// for all points in contact. With an nx x ny grid on length L, width W:
//   sum x_i^2 = ny * L^2 * sum_{a=0}^{nx-1} (a/(nx-1) - 1/2)^2.
// See docs/contact.md and effectiveStiffness().
#pragma once

#include <string>
#include <vector>

#include "fulcrum/engine/data.h"
#include "fulcrum/engine/model.h"
#include "fulcrum/sim/ground.h"

namespace fulcrum::sim {

struct ContactParams {
  double stiffness = 2.0e4;              // N/m per point, normal
  double damping = 2.0e2;                // N s/m per point, normal
  double tangential_stiffness = 2.0e4;   // N/m per point
  double tangential_damping = 2.0e2;     // N s/m per point
  double friction = 0.8;                 // Coulomb coefficient mu
};

struct SoleSpec {
  std::string name;        // e.g. "left_sole"
  std::string frame;       // model frame the sole is attached to (link or extra frame)
  Transform placement;     // sole frame in that frame
  double length = 0.1;     // along x_S
  double width = 0.05;     // along y_S
  int nx = 2, ny = 2;      // grid (>= 2 each: the corners at least)
  ContactParams params;
};

enum class PointContact : unsigned char { Lifted = 0, Touching = 1, Sliding = 2 };
enum class FootContact : unsigned char { Lifted = 0, Touching = 1, Sliding = 2, Partial = 3 };

// The one name of each status ("lifted", "touching", "sliding", "partial"), used
// by the C API (fulcrum_contact_status_name), Python (sole_wrenches' "status"),
// the CLI and the logs; "unknown" for a value outside the enum.
const char* pointContactName(PointContact c);
const char* footContactName(FootContact c);

struct ContactPointState {
  Vec3 anchor = Vec3::Zero();  // tangential spring anchor, ground frame (z = 0)
  PointContact status = PointContact::Lifted;
};

// ---- collision geometry (docs/contact.md, "Collision geometry") -------------
//
// A geometry on a body touches the ground through a fixed set of contact
// points ("slots"): a sphere 1 (its lowest point), a capsule 2 (the lowest
// points of its end spheres), a cylinder 6 (per cap the lowest rim point and
// the rim points 120 degrees either side of it), a box 8 (its corners), a
// convex hull its vertices. Each slot that penetrates is a compliant point
// contact: the normal force as a sole point's, f_n = max(0, k d - c d'), and
// the tangential element an elasto-plastic spring-damper whose elongation e
// (ground axes, in the slot's ContactPointState::anchor) grows with the slip
// velocity of the body at the contact point, e += dt v_t, and is shortened
// along its own line when k |e| would exceed mu f_n. The contact point is the
// slot's deepest point moved up to the ground surface (p + d n): for a sphere
// or a cylinder rolling without slipping its velocity is zero, so rolling is
// not braked (a spring anchored to a material point would brake it).
enum class GeometryKind : unsigned char { Sphere = 0, Capsule = 1, Cylinder = 2, Box = 3, Convex = 4 };
const char* geometryKindName(GeometryKind k);

struct GeometrySpec {
  std::string name;          // e.g. "left_knee_link/collision[0]"
  std::string frame;         // model frame (a link or an extra frame) it is attached to
  Transform placement;       // geometry frame in that frame
  GeometryKind kind = GeometryKind::Sphere;
  double radius = 0.0;       // sphere, capsule, cylinder [m]
  double length = 0.0;       // capsule (between the end spheres' centres), cylinder: along z [m]
  Vec3 size = Vec3::Zero();  // box: edge lengths along x, y, z [m]
  std::vector<Vec3> vertices;  // convex: the hull's vertices, geometry frame (4 or more, not all on one plane)
  ContactParams params;      // per slot
};

struct Geometry {
  GeometrySpec spec;
  int body = -1;
  Transform in_body;         // geometry frame in the body frame
  Vec3 bound_center = Vec3::Zero();  // bounding sphere, geometry frame (the broad phase)
  double bound_radius = 0.0;
  int first_point = 0;       // its first slot in the flat point array (after the soles' points)
  int npoints = 0;
};

// One slot's contact in the last evaluation (status Lifted: not touching; the
// other fields then zero).
struct GeometryContact {
  Vec3 point = Vec3::Zero();   // contact point on the ground surface, world
  Vec3 normal = Vec3::Zero();  // the ground's normal (out of the ground), world
  Vec3 force = Vec3::Zero();   // ground -> body, world
  double depth = 0.0;          // penetration along the normal [m]
  PointContact status = PointContact::Lifted;
};

// Validated sole geometry, resolved against a model.
struct Sole {
  SoleSpec spec;
  int body = -1;               // body carrying the sole (-1: world, not allowed)
  Transform sole_in_body;      // sole frame in the body frame
  std::vector<Vec3> points;    // contact points in the sole frame
  int first_point = 0;         // index of the first point in the flat point array
};

// Per-step contact output.
struct SoleWrench {
  Force wrench_world;          // ground -> foot wrench, world coordinates about the world origin
  Force wrench_body;           // the same wrench, world axes about the sole body's origin (exact far from the origin)
  Vec3 force_world = Vec3::Zero();
  Vec3 cop_world = Vec3::Zero();  // centre of pressure (only meaningful when normal force > 0)
  double normal_force = 0.0;
  FootContact status = FootContact::Lifted;
  int points_in_contact = 0;
};

class ContactModel {
 public:
  // Throws ModelError naming the sole or geometry and the bad field or unknown frame.
  ContactModel(const Model& model, const std::vector<SoleSpec>& soles, const std::vector<GeometrySpec>& geometries = {});

  // The soles' contact points; the geometries' slots follow them in the flat
  // point array (numPoints() + numGeometryPoints() in all).
  int numPoints() const { return npoints_; }
  int numGeometryPoints() const { return ngeom_points_; }
  const std::vector<Sole>& soles() const { return soles_; }
  const std::vector<Geometry>& geometries() const { return geometries_; }

  // Computes contact forces from the kinematics in data (forwardKinematics with v
  // must have run) and the ground at time t. Writes one world wrench per body into
  // fext (size nb, zeroed first) and per-sole results. Point states are read and,
  // when update_anchors is set, updated (slip resets, touch-down anchoring).
  void compute(const Model& model, const Data& data, const Ground& ground, double t,
               std::vector<ContactPointState>& points, bool update_anchors, std::vector<Force>& fext,
               std::vector<SoleWrench>& out) const;

  // The geometries' contact forces, added to fext (after compute()), one
  // GeometryContact per slot into out (numGeometryPoints()). points is the
  // whole flat array (the slots from numPoints() on); with update_anchors the
  // slots' elongations and statuses advance by the step dt. Allocation-free.
  void computeGeometry(const Model& model, const Data& data, const Ground& ground, double t, double dt,
                       std::vector<ContactPointState>& points, bool update_anchors, std::vector<Force>& fext,
                       std::vector<GeometryContact>& out) const;

  // k_e of sole s about its x (roll) and y (pitch) axes, all points in contact.
  Vec3 effectiveStiffness(int s) const;

 private:
  std::vector<Sole> soles_;
  std::vector<Geometry> geometries_;
  int npoints_ = 0;
  int ngeom_points_ = 0;
};

}  // namespace fulcrum::sim
