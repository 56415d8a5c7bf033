// scenario::loadCollisionGeometry (docs/contact.md, "Collision geometry from
// the URDF"): a small URDF written here (a sphere, a box, a cylinder, an ASCII
// STL cube, a world-welded link, a link welded to its parent), bad input, and
// the shared G1 and H1 (skipped when ../shared is absent).
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "fulcrum/robots/mesh_path.h"
#include "fulcrum/robots/urdf_loader.h"
#include "fulcrum/scenario/collisions.h"
#include "fulcrum/scenario/mesh.h"
#include "fulcrum/scenario/scenario.h"
#include "fulcrum/sim/world.h"

namespace fs = std::filesystem;
using namespace fulcrum;
using scenario::CollisionOptions;
using scenario::loadCollisionGeometry;
using sim::GeometryKind;
using sim::GeometrySpec;

namespace {

bool inCi() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

// Skips (or, under CI=true, fails) when an input of the test is absent.
#define REQUIRE_PRESENT(path, what)                                                              \
  do {                                                                                           \
    if (!fs::exists(path)) {                                                                     \
      if (inCi()) FAIL() << (path) << " is absent (" << (what) << "); CI=true: it must be there"; \
      GTEST_SKIP() << (path) << " is absent (" << (what) << ")";                                 \
    }                                                                                            \
  } while (0)

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// An ASCII STL of the given triangles.
std::string stl(const std::vector<std::array<Vec3, 3>>& tris) {
  std::ostringstream s;
  s << "solid t\n";
  for (const auto& t : tris) {
    s << " facet normal 0 0 0\n  outer loop\n";
    for (const Vec3& v : t) s << "   vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
    s << "  endloop\n endfacet\n";
  }
  s << "endsolid t\n";
  return s.str();
}

// The cube [-1, 1]^3 as 12 triangles.
std::string cubeStl() {
  std::vector<std::array<Vec3, 3>> tris;
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {-1.0, 1.0}) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      Vec3 c[4];
      const double uv[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (int k = 0; k < 4; ++k) {
        c[k][axis] = side;
        c[k][u] = uv[k][0];
        c[k][w] = uv[k][1];
      }
      tris.push_back({c[0], c[1], c[2]});
      tris.push_back({c[0], c[2], c[3]});
    }
  return stl(tris);
}

const char* kInertial = R"(<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)";

// A fixed-base arm: base (welded to the world, one collision), arm (revolute:
// sphere, box), hand (welded to arm: cylinder, the cube mesh), foot
// (revolute: a sphere, for skip_links).
std::string smallUrdf(const std::string& hand_mesh = "meshes/cube.stl", const std::string& sphere_radius = "0.05") {
  std::string u = R"(<robot name="small">
  <link name="base"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
  <link name="arm">)" + std::string(kInertial) + R"(
    <collision name="ball"><origin xyz="0.1 0.2 0.3"/><geometry><sphere radius=")" + sphere_radius + R"("/></geometry></collision>
    <collision name="ball"><origin xyz="0 0 0.5" rpy="0 0 1.5707963267948966"/><geometry><box size="0.1 0.2 0.4"/></geometry></collision>
  </link>
  <link name="hand">
    <collision><origin xyz="0 0 -0.25"/><geometry><cylinder radius="0.03" length="0.12"/></geometry></collision>
    <collision><geometry><mesh filename=")" + hand_mesh + R"(" scale="0.5 0.25 2"/></geometry></collision>
  </link>
  <link name="foot">)" + std::string(kInertial) + R"(
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="j_arm" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  <joint name="j_hand" type="fixed"><parent link="arm"/><child link="hand"/><origin xyz="0 0 0.6"/></joint>
  <joint name="j_foot" type="revolute"><parent link="arm"/><child link="foot"/><origin xyz="0 0 -0.6"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
</robot>
)";
  return u;
}

class SmallRobot : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fulcrum_collisions_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "meshes");
    write(dir_ / "meshes/cube.stl", cubeStl());
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Loads text as robot.urdf in the temp folder; the URDF path is returned in path.
  scenario::CollisionGeometry load(const std::string& text, const CollisionOptions& o = {}) {
    path_ = (dir_ / "robot.urdf").string();
    write(path_, text);
    const Model model = robots::loadUrdfString(text, path_).model;
    return loadCollisionGeometry(text, path_, model, o);
  }
  // The ScenarioError's message for text.
  std::string error(const std::string& text) {
    try {
      load(text);
    } catch (const scenario::ScenarioError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no ScenarioError";
    return "";
  }
  fs::path dir_;
  std::string path_;
};

const GeometrySpec* byName(const std::vector<GeometrySpec>& g, const std::string& name) {
  for (const GeometrySpec& s : g)
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace

TEST_F(SmallRobot, KindsSizesPlacementsFramesAndNamesAsInTheUrdf) {
  CollisionOptions o;
  o.params.stiffness = 1.5e5;
  sim::ContactParams hand_params;
  hand_params.friction = 0.3;
  o.link_params = {{"hand", hand_params}};
  const auto cg = load(smallUrdf(), o);
  std::vector<std::string> names;
  for (const GeometrySpec& g : cg.geometries) names.push_back(g.name);
  // base is welded to the world: left out. Links by name, then file order.
  EXPECT_EQ(names, (std::vector<std::string>{"arm/collision[0]", "arm/collision[1]", "foot/collision[0]",
                                             "hand/collision[0]", "hand/collision[1]"}));
  EXPECT_TRUE(cg.warnings.empty());

  const GeometrySpec& ball = cg.geometries[0];
  EXPECT_EQ(ball.kind, GeometryKind::Sphere);
  EXPECT_EQ(ball.frame, "arm");
  EXPECT_EQ(ball.radius, 0.05);
  EXPECT_EQ(ball.placement.p, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(ball.params.stiffness, 1.5e5);
  EXPECT_EQ(ball.params.friction, sim::ContactParams{}.friction);

  const GeometrySpec& box = cg.geometries[1];
  EXPECT_EQ(box.kind, GeometryKind::Box);
  EXPECT_EQ(box.size, Vec3(0.1, 0.2, 0.4));
  EXPECT_EQ(box.placement.p, Vec3(0, 0, 0.5));
  // rpy (0, 0, pi/2): x_geometry = y_link, y_geometry = -x_link.
  const Mat3 Rz = (Mat3() << 0, -1, 0, 1, 0, 0, 0, 0, 1).finished();
  EXPECT_LT((box.placement.R - Rz).cwiseAbs().maxCoeff(), 1e-15);

  const GeometrySpec& cyl = cg.geometries[3];
  EXPECT_EQ(cyl.kind, GeometryKind::Cylinder);
  EXPECT_EQ(cyl.frame, "hand");
  EXPECT_EQ(cyl.radius, 0.03);
  EXPECT_EQ(cyl.length, 0.12);
  EXPECT_EQ(cyl.placement.p, Vec3(0, 0, -0.25));
  EXPECT_EQ(cyl.params.friction, 0.3);
  EXPECT_EQ(cyl.params.stiffness, sim::ContactParams{}.stiffness);  // the link's own params replace o.params

  const GeometrySpec& mesh = cg.geometries[4];
  EXPECT_EQ(mesh.kind, GeometryKind::Convex);
  EXPECT_EQ(mesh.frame, "hand");
  EXPECT_TRUE(mesh.placement.R.isIdentity(0.0));
  EXPECT_EQ(mesh.placement.p, Vec3::Zero());
}

TEST_F(SmallRobot, LinkWeldedToItsParentIsAModelFrameOnThatBody) {
  const std::string text = smallUrdf();
  const Model model = robots::loadUrdfString(text, "robot.urdf").model;
  const int hand = model.frameIndex("hand"), arm = model.frameIndex("arm");
  ASSERT_GE(hand, 0);
  ASSERT_GE(arm, 0);
  EXPECT_EQ(model.frames[hand].body, model.frames[arm].body);
  EXPECT_GE(model.frames[arm].body, 0);
  EXPECT_EQ(model.frames[model.frameIndex("base")].body, -1);
  EXPECT_EQ(model.frames[hand].placement.p, Vec3(0, 0, 0.6));
  // A World takes the geometries (the hand's resolve to arm's body).
  const auto cg = load(text);
  sim::World w(model, std::make_shared<sim::StaticGround>(), {}, {}, sim::WorldConfig{}, {}, cg.geometries);
  ASSERT_EQ(w.contact().geometries().size(), 5u);
  EXPECT_EQ(w.contact().geometries()[4].body, model.frames[arm].body);
  EXPECT_EQ(w.contact().geometries()[4].in_body.p, Vec3(0, 0, 0.6));
  // 1 + 8 + 1 + 6 + 8 slots.
  EXPECT_EQ(w.contact().numGeometryPoints(), 24);
}

TEST_F(SmallRobot, SkipLinksLeavesTheirCollisionsOut) {
  CollisionOptions o;
  o.skip_links = {"hand", "foot"};
  const auto cg = load(smallUrdf(), o);
  ASSERT_EQ(cg.geometries.size(), 2u);
  EXPECT_EQ(cg.geometries[0].name, "arm/collision[0]");
  EXPECT_EQ(cg.geometries[1].name, "arm/collision[1]");
}

TEST_F(SmallRobot, CubeMeshHullIsItsEightCornersScaled) {
  const auto cg = load(smallUrdf());
  const GeometrySpec* mesh = byName(cg.geometries, "hand/collision[1]");
  ASSERT_NE(mesh, nullptr);
  std::vector<Vec3> expected;
  for (double x : {-0.5, 0.5})
    for (double y : {-0.25, 0.25})
      for (double z : {-2.0, 2.0}) expected.emplace_back(x, y, z);  // lexicographic
  EXPECT_EQ(mesh->vertices, expected);
}

TEST_F(SmallRobot, PackageUrlResolvesAsTheViewerResolves) {
  // package://PKG/REST against the URDF's folder named PKG.
  const fs::path pkg = dir_ / "mypkg";
  fs::create_directories(pkg / "meshes");
  write(pkg / "meshes/cube.stl", cubeStl());
  const std::string text = smallUrdf("package://mypkg/meshes/cube.stl");
  write(pkg / "robot.urdf", text);
  const Model model = robots::loadUrdfString(text, "x").model;
  const auto cg = loadCollisionGeometry(text, (pkg / "robot.urdf").string(), model, {});
  EXPECT_EQ(cg.geometries.back().vertices.size(), 8u);
  EXPECT_EQ(robots::resolveMesh("package://mypkg/meshes/cube.stl", pkg), (pkg / "meshes/cube.stl").string());
}

TEST(CollisionHull, ReductionKeepsExtremeVerticesOfTheHull) {
  // 200 points on a sphere of radius 1 (Fibonacci): all hull vertices.
  std::vector<Vec3> pts;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1 - z * z), phi = 2.399963229728653 * i;
    pts.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  const std::vector<Vec3> hull = scenario::convexHullVertices(pts);
  EXPECT_EQ(hull.size(), 200u);
  const std::vector<Vec3> red = scenario::reduceHull(hull, 32);
  ASSERT_EQ(red.size(), 32u);
  EXPECT_TRUE(std::is_sorted(red.begin(), red.end(), [](const Vec3& a, const Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  }));
  for (const Vec3& v : red) EXPECT_NE(std::find(hull.begin(), hull.end(), v), hull.end());
  // The extremes along +-z are kept (the poles of this set: z = +-0.995).
  double zmax = -2, zmin = 2;
  for (const Vec3& v : red) zmax = std::max(zmax, v.z()), zmin = std::min(zmin, v.z());
  EXPECT_EQ(zmax, pts.front().z());
  EXPECT_EQ(zmin, pts.back().z());
  EXPECT_NEAR(zmax, 0.995, 1e-15);
  EXPECT_EQ(scenario::reduceHull(hull, 32), red);  // deterministic
  EXPECT_EQ(scenario::reduceHull(hull, 500), hull);
}

TEST(CollisionHull, ReductionKeepsTheCornersOfAFootSole) {
  // A sole 0.2 x 0.1 (its 4 corners at z = 0) under a dome of 300 points.
  std::vector<Vec3> pts = {Vec3(-0.1, -0.05, 0), Vec3(-0.1, 0.05, 0), Vec3(0.1, -0.05, 0), Vec3(0.1, 0.05, 0)};
  for (int i = 0; i < 300; ++i) {
    const double z = 1.0 - (i + 0.5) / 300, r = std::sqrt(1 - z * z), phi = 2.399963229728653 * i;
    pts.emplace_back(0.09 * r * std::cos(phi), 0.045 * r * std::sin(phi), 0.001 + 0.06 * z);
  }
  const std::vector<Vec3> hull = scenario::convexHullVertices(pts);
  ASSERT_GT(hull.size(), 32u);
  const std::vector<Vec3> red = scenario::reduceHull(hull, 32);
  ASSERT_EQ(red.size(), 32u);
  for (int k = 0; k < 4; ++k) EXPECT_NE(std::find(red.begin(), red.end(), pts[k]), red.end()) << pts[k].transpose();
  EXPECT_THROW(scenario::reduceHull(hull, 3), std::invalid_argument);
}

TEST_F(SmallRobot, BadInputOneLineStartingWithTheUrdfPath) {
  auto check = [&](const std::string& msg, const std::string& part) {
    EXPECT_EQ(msg.rfind(path_ + ": ", 0), 0u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_NE(msg.find(part), std::string::npos) << msg;
  };
  check(error(smallUrdf("meshes/missing.stl")), "hand/collision[1]: mesh 'meshes/missing.stl' not found: " + (dir_ / "meshes/missing.stl").string());
  fs::create_directories(dir_ / "meshes/dir.stl");
  check(error(smallUrdf("meshes/dir.stl")), "hand/collision[1]: mesh 'meshes/dir.stl' is a directory");
  write(dir_ / "meshes/garbage.stl", "\x01\x02\x03 these bytes are not a mesh");
  check(error(smallUrdf("meshes/garbage.stl")), "hand/collision[1]: mesh '" + (dir_ / "meshes/garbage.stl").string() + "': ");
  write(dir_ / "meshes/triangle.stl", stl({{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}}));
  check(error(smallUrdf("meshes/triangle.stl")), "hand/collision[1]: mesh '" + (dir_ / "meshes/triangle.stl").string() +
                                                    "': degenerate: 3 vertices, fewer than 4 points off one plane");
  // Four points on one plane (a flat square of two triangles).
  write(dir_ / "meshes/square.stl", stl({{Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(1, 1, 1)}, {Vec3(0, 0, 1), Vec3(1, 1, 1), Vec3(0, 1, 1)}}));
  check(error(smallUrdf("meshes/square.stl")), "degenerate: 4 vertices, fewer than 4 points off one plane");
  check(error(smallUrdf("meshes/cube.stl", "0")), "arm/collision[0]: sphere radius must be positive, got 0");
  check(error(smallUrdf("meshes/cube.stl", "-0.1")), "arm/collision[0]: sphere radius must be positive, got -0.1");
  std::string zero_box = smallUrdf();
  zero_box.replace(zero_box.find("0.1 0.2 0.4"), 11, "0.1 0 0.4");
  check(error(zero_box), "arm/collision[1]: box size y must be positive, got 0");

  CollisionOptions o;
  o.skip_links = {"nope"};
  try {
    load(smallUrdf(), o);
    ADD_FAILURE() << "no error";
  } catch (const scenario::ScenarioError& e) {
    check(e.what(), "skip_links names 'nope', not a link of the URDF");
  }
}

namespace {

struct SharedRobot {
  std::string path, text;
  Model model;
};

SharedRobot shared(const std::string& rel) {
  SharedRobot r;
  r.path = (fs::path(FULCRUM_SHARED_ROBOTS) / rel).string();
  r.text = slurp(r.path);
  r.model = robots::loadUrdfString(r.text, r.path, robots::UrdfOptions{true}).model;
  return r;
}

// The Hausdorff distance between the hulls of a and b (convex: the largest
// difference of their support functions), over 20000 directions.
double hullDistance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  const int n = 20000;
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1 - z * z), phi = 2.399963229728653 * i;
    const Vec3 d(r * std::cos(phi), r * std::sin(phi), z);
    double ha = -1e300, hb = -1e300;
    for (const Vec3& v : a) ha = std::max(ha, v.dot(d));
    for (const Vec3& v : b) hb = std::max(hb, v.dot(d));
    worst = std::max(worst, std::abs(ha - hb));
  }
  return worst;
}

// Per mesh collision: the raw vertex count, hull count, reduced count and how
// far the full hull reaches beyond the reduced one (printed for
// docs/contact.md); checks each reduced vertex is a vertex of the mesh.
void checkMeshes(const SharedRobot& r, const scenario::CollisionGeometry& cg, int max_vertices) {
  const fs::path dir = fs::path(r.path).parent_path();
  using Clock = std::chrono::steady_clock;
  double t_read = 0, t_hull = 0, t_reduce = 0;  // ms
  const auto ms = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  for (const robots::LinkCollisions& lc : robots::loadUrdfCollisions(r.text, r.path))
    for (const robots::CollisionShape& c : lc.shapes) {
      if (c.shape.kind != robots::VisualShape::Kind::Mesh) continue;
      const std::string name = lc.link + "/collision[" + std::to_string(c.index) + "]";
      const GeometrySpec* g = byName(cg.geometries, name);
      ASSERT_NE(g, nullptr) << name;
      const auto t0 = Clock::now();
      const scenario::TriangleMesh m = scenario::readMesh(robots::resolveMesh(c.shape.mesh_filename, dir), c.shape.mesh_scale);
      const auto t1 = Clock::now();
      std::set<std::array<double, 3>> verts;
      std::vector<Vec3> pts;
      for (std::size_t i = 0; i + 2 < m.positions.size(); i += 3) {
        verts.insert({m.positions[i], m.positions[i + 1], m.positions[i + 2]});
        pts.emplace_back(m.positions[i], m.positions[i + 1], m.positions[i + 2]);
      }
      const auto t2 = Clock::now();
      const std::vector<Vec3> full = scenario::convexHullVertices(pts);
      const auto t3 = Clock::now();
      const std::vector<Vec3> reduced = scenario::reduceHull(full, max_vertices);
      const auto t4 = Clock::now();
      t_read += ms(t0, t1);
      t_hull += ms(t2, t3);
      t_reduce += ms(t3, t4);
      EXPECT_EQ(reduced, g->vertices) << name;
      const std::size_t hull = full.size();
      EXPECT_LE(g->vertices.size(), static_cast<std::size_t>(max_vertices)) << name;
      EXPECT_EQ(g->vertices.size(), std::min<std::size_t>(hull, max_vertices)) << name;
      for (const Vec3& v : g->vertices) EXPECT_TRUE(verts.count({v.x(), v.y(), v.z()})) << name << ": " << v.transpose();
      Vec3 lo = full[0], hi = full[0];
      for (const Vec3& v : full) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
      std::printf("  %-36s raw %6zu  hull %4zu  kept %3zu  size %5.1f mm  cut %4.1f mm\n", name.c_str(), pts.size(), hull,
                  g->vertices.size(), 1e3 * (hi - lo).maxCoeff(), 1e3 * hullDistance(full, g->vertices));
    }
  std::printf("  meshes: read (assimp) %.1f ms, hulls (qhull) %.1f ms, reductions %.1f ms\n", t_read, t_hull, t_reduce);
}

}  // namespace

TEST(SharedRobots, G1CollisionsLoadAndBuildAWorld) {
  REQUIRE_PRESENT(fs::path(FULCRUM_SHARED_ROBOTS) / "g1", "the shared robots");
  const SharedRobot r = shared("g1/g1_29dof_rev_1_0.urdf");
  const auto t0 = std::chrono::steady_clock::now();
  const auto cg = loadCollisionGeometry(r.text, r.path, r.model, {});
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("G1: %zu geometries loaded in %.1f ms\n", cg.geometries.size(), ms);
  int count[5] = {0, 0, 0, 0, 0};
  for (const GeometrySpec& g : cg.geometries) ++count[static_cast<int>(g.kind)];
  EXPECT_EQ(cg.geometries.size(), 36u);
  EXPECT_EQ(count[static_cast<int>(GeometryKind::Convex)], 24);
  EXPECT_EQ(count[static_cast<int>(GeometryKind::Sphere)], 8);
  EXPECT_EQ(count[static_cast<int>(GeometryKind::Cylinder)], 4);
  for (const std::string& w : cg.warnings) std::printf("warning: %s\n", w.c_str());
  checkMeshes(r, cg, 32);
  // The same geometry twice: bit-identical.
  const auto again = loadCollisionGeometry(r.text, r.path, r.model, {});
  ASSERT_EQ(again.geometries.size(), cg.geometries.size());
  for (std::size_t i = 0; i < cg.geometries.size(); ++i) EXPECT_EQ(again.geometries[i].vertices, cg.geometries[i].vertices);
  sim::World w(r.model, std::make_shared<sim::StaticGround>(), {}, {}, sim::WorldConfig{}, {}, cg.geometries);
  EXPECT_EQ(w.contact().geometries().size(), 36u);
}

TEST(SharedRobots, H1CollisionsLoadAndBuildAWorld) {
  REQUIRE_PRESENT(fs::path(FULCRUM_SHARED_ROBOTS) / "h1", "the shared robots");
  const SharedRobot r = shared("h1/h1.urdf");
  const auto cg = loadCollisionGeometry(r.text, r.path, r.model, {});
  int count[5] = {0, 0, 0, 0, 0};
  for (const GeometrySpec& g : cg.geometries) ++count[static_cast<int>(g.kind)];
  std::printf("H1: %zu geometries: %d spheres, %d cylinders, %d boxes, %d meshes\n", cg.geometries.size(),
              count[0], count[2], count[3], count[4]);
  EXPECT_EQ(cg.geometries.size(), 23u);
  EXPECT_EQ(count[static_cast<int>(GeometryKind::Sphere)], 4);
  EXPECT_EQ(count[static_cast<int>(GeometryKind::Cylinder)], 16);
  EXPECT_EQ(count[static_cast<int>(GeometryKind::Box)], 3);
  checkMeshes(r, cg, 32);
  sim::World w(r.model, std::make_shared<sim::StaticGround>(), {}, {}, sim::WorldConfig{}, {}, cg.geometries);
  EXPECT_EQ(w.contact().geometries().size(), 23u);
}
