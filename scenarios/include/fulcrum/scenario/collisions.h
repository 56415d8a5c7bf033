// The model's URDF <collision> elements as sim::GeometrySpecs (docs/contact.md,
// "Collision geometry from the URDF").
//
// Sphere, box and cylinder are taken as themselves. A <mesh filename scale>
// (STL, OBJ, DAE: scenario::readMesh, paths resolved by robots::resolveMesh as
// the viewer resolves them) becomes the convex hull of its scaled vertices
// (qhull), its vertices sorted lexicographically (x, then y, then z). A hull
// with more than max_hull_vertices vertices is reduced, deterministically
// (no randomness, no libm beyond the correctly rounded sqrt: the same choice
// on every machine), to a subset of its vertices: first those extreme along the 26 directions (+-1, +-1, +-1),
// the axes and (+-1, +-1, 0) with its permutations, in that order; then,
// one at a time until max_hull_vertices are kept, the extreme vertex along
// the direction where the kept set falls shortest of the full hull, over the
// 1730 primitive integer directions (a, b, c) with max(|a|, |b|, |c|) <= 6
// (ties: the first direction, the lexicographically smallest vertex). If the
// kept vertices lie on one plane the last is replaced by the hull vertex
// farthest from it. The kept set's hull is an inner approximation: it keeps
// the corners of a box-like shape (the sole of a foot: the extremes along
// (+-1, +-1, -1)) and the extents along x, y and z, and cuts into the rounded
// parts between (on the public G1: 1.1 to 12.9 mm, docs/contact.md).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "fulcrum/engine/model.h"
#include "fulcrum/sim/contact.h"

namespace fulcrum::scenario {

struct CollisionOptions {
  sim::ContactParams params;                                            // every geometry's, unless overridden
  std::vector<std::pair<std::string, sim::ContactParams>> link_params;  // per URDF link name (sorted by name)
  std::vector<std::string> skip_links;  // links whose collisions are left out (e.g. the ones carrying a sole)
  int max_hull_vertices = 32;           // a mesh hull with more vertices is reduced (deterministically) to this many
};

struct CollisionGeometry {
  std::vector<sim::GeometrySpec> geometries;  // in URDF link order, then <collision> order
  std::vector<std::string> warnings;          // one line each
};

// The <collision> elements of every link of `model` (loaded from urdf_text)
// that moves (links welded to the world are left out: they cannot touch the
// ground), links in name order (as urdfdom keeps them), then each link's
// <collision> elements in file order. Each geometry's frame is the link's
// name (a model frame; a link welded to its parent by a fixed joint is one
// too), its placement the <collision><origin>, its name "LINK/collision[i]"
// (i counts the link's <collision> elements from 0), its params
// options.params or the link's entry in options.link_params. Warnings: one
// line when hulls were reduced (how many, and the first few with their
// counts). Throws ScenarioError (one line starting with urdf_path) for a mesh
// that is missing, unreadable or degenerate (fewer than 4 points off one
// plane), for a geometry of zero or negative size, for a link named in
// skip_links or link_params that the URDF does not have (or named twice in
// link_params), and for max_hull_vertices < 4.
CollisionGeometry loadCollisionGeometry(const std::string& urdf_text, const std::string& urdf_path,
                                        const Model& model, const CollisionOptions& options);

// The convex hull of points (qhull): its vertices, sorted lexicographically.
// Throws std::runtime_error when fewer than 4 points lie off one plane.
std::vector<Vec3> convexHullVertices(const std::vector<Vec3>& points);

// At most max_vertices of the hull's vertices (sorted), chosen as the
// reduction above describes; the hull itself when it has no more.
std::vector<Vec3> reduceHull(const std::vector<Vec3>& hull, int max_vertices);

}  // namespace fulcrum::scenario
