// Shared helpers for the tests: robot paths, seeded random states, tolerances.
#pragma once

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/engine.h"
#include "robots/urdf/urdf_loader.h"

namespace fulcrum::test {

inline std::string sharedRobots() { return FULCRUM_SHARED_ROBOTS; }
inline std::string testData(const std::string& f) { return std::string(FULCRUM_TEST_DATA) + "/" + f; }

// The URDFs in ../shared/robots (empty when the folder is absent).
inline std::vector<std::string> sharedUrdfs() {
  std::vector<std::string> out;
  namespace fs = std::filesystem;
  const fs::path root(sharedRobots());
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  for (const auto& dir : fs::directory_iterator(root, ec)) {
    if (!dir.is_directory()) continue;
    for (const auto& f : fs::directory_iterator(dir.path()))
      if (f.path().extension() == ".urdf") out.push_back(f.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

#define FULCRUM_SKIP_WITHOUT_SHARED()                                        \
  do {                                                                       \
    if (::fulcrum::test::sharedUrdfs().empty())                              \
      GTEST_SKIP() << "no robots in " << ::fulcrum::test::sharedRobots();    \
  } while (0)

// Random configuration: joints uniform in [-1, 1] (or within finite limits),
// base position in [-1, 1]^3 and a uniformly random unit quaternion.
inline VecX randomConfiguration(const Model& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  VecX q = m.neutral();
  if (m.floating) {
    for (int k = 0; k < 3; ++k) q[k] = U(rng);
    Vec4 w(U(rng), U(rng), U(rng), U(rng));
    w.normalize();
    q.segment<4>(3) = w;
  }
  for (int j = 0; j < m.njoints; ++j) q[m.jointQ(j)] = U(rng);
  return q;
}

inline VecX randomVector(int n, std::mt19937_64& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> U(-scale, scale);
  VecX x(n);
  for (int k = 0; k < n; ++k) x[k] = U(rng);
  return x;
}

// Integrates q by v * dt (free-flyer on SO(3): body-frame angular velocity).
inline VecX integrate(const Model& m, const VecX& q, const VecX& v, double dt) {
  VecX out = q;
  int off_q = 0, off_v = 0;
  if (m.floating) {
    const Quat Q(q[3], q[4], q[5], q[6]);
    const Mat3 R = Q.normalized().toRotationMatrix();
    out.segment<3>(0) = q.segment<3>(0) + R * v.segment<3>(3) * dt;  // v_B in root axes
    const Vec3 w = v.segment<3>(0) * dt;
    const double th = w.norm();
    Quat dQ = th > 0 ? Quat(Eigen::AngleAxisd(th, w / th)) : Quat::Identity();
    Quat Qn = (Q.normalized() * dQ).normalized();
    out[3] = Qn.w(); out[4] = Qn.x(); out[5] = Qn.y(); out[6] = Qn.z();
    off_q = 7;
    off_v = 6;
  }
  out.segment(off_q, m.nq - off_q) += v.segment(off_v, m.nv - off_v) * dt;
  return out;
}

}  // namespace fulcrum::test
