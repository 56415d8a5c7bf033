// Generated test robots as URDF text (bench_peers, fulcrum_trajectory).
#pragma once

#include <cstdio>
#include <random>
#include <string>

namespace fulcrum::peers {

// Chains and complete binary trees (heap order) of n bodies on a fixed base,
// revolute joints with tilted frames and axes cycling through five
// directions, non-trivial inertias; deterministic.
inline std::string generatedUrdf(bool tree, int n) {
  std::mt19937_64 rng(7 + 2 * n + (tree ? 1 : 0));
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const char* axes[5] = {"1 0 0", "0 1 0", "0 0 1", "0.7071067811865476 0.7071067811865476 0",
                         "0 0.4472135954999579 -0.8944271910380534"};
  auto inertial = [&]() {
    char b[512];
    std::snprintf(b, sizeof b,
                  "<inertial><origin xyz=\"%.6f %.6f %.6f\" rpy=\"%.4f %.4f %.4f\"/><mass value=\"%.4f\"/>"
                  "<inertia ixx=\"%.6f\" ixy=\"0\" ixz=\"0\" iyy=\"%.6f\" iyz=\"0\" izz=\"%.6f\"/></inertial>",
                  0.05 * U(rng), 0.05 * U(rng), 0.1 + 0.05 * U(rng), U(rng), U(rng), U(rng), 1.0 + 0.5 * U(rng),
                  0.01 + 0.0025 * U(rng), 0.01 + 0.0025 * U(rng), 0.01 + 0.0025 * U(rng));
    return std::string(b);
  };
  std::string s = "<?xml version=\"1.0\"?>\n<robot name=\"gen\">\n<link name=\"l0\">" + inertial() + "</link>\n";
  for (int i = 1; i <= n; ++i) {
    const int parent = tree ? i / 2 : i - 1;
    char b[512];
    std::snprintf(b, sizeof b,
                  "<joint name=\"j%d\" type=\"revolute\"><parent link=\"l%d\"/><child link=\"l%d\"/>"
                  "<origin xyz=\"%.4f %.4f %.4f\" rpy=\"%.4f %.4f %.4f\"/><axis xyz=\"%s\"/>"
                  "<limit lower=\"-3\" upper=\"3\" effort=\"100\" velocity=\"10\"/></joint>\n",
                  i, parent, i, 0.05 * U(rng), 0.05 * U(rng), 0.2 + 0.05 * U(rng), 0.3 * U(rng), 0.3 * U(rng),
                  0.3 * U(rng), axes[i % 5]);
    s += b;
    s += "<link name=\"l" + std::to_string(i) + "\">" + inertial() + "</link>\n";
  }
  return s + "</robot>\n";
}

}  // namespace fulcrum::peers
