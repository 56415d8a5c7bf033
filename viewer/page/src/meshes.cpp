// Meshes: read by scenario::readMesh (assimp: STL, OBJ, DAE and the other
// formats it knows), decimated by vertex clustering and quantised for the page.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>


#include "parts.h"

namespace fulcrum::view::detail {

Mesh decimate(const Mesh& m, int cells) {
  const std::size_t nv = m.positions.size() / 3;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], static_cast<double>(m.positions[3 * v + c]));
      hi[c] = std::max(hi[c], static_cast<double>(m.positions[3 * v + c]));
    }
  const double h = (hi - lo).maxCoeff() / cells;
  if (!(h > 0)) return m;
  // Each vertex's cell; clusters numbered in cell order (deterministic).
  std::vector<std::array<std::int64_t, 3>> cell(nv);
  for (std::size_t v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c)
      cell[v][c] = static_cast<std::int64_t>(std::floor((m.positions[3 * v + c] - lo[c]) / h));
  std::vector<std::uint32_t> order(nv);
  for (std::size_t v = 0; v < nv; ++v) order[v] = static_cast<std::uint32_t>(v);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return cell[a] < cell[b] || (cell[a] == cell[b] && a < b); });
  std::vector<std::uint32_t> cluster(nv);
  std::vector<double> sum;
  std::vector<int> count;
  for (std::size_t i = 0; i < nv; ++i) {
    if (i == 0 || cell[order[i]] != cell[order[i - 1]]) {
      sum.insert(sum.end(), {0.0, 0.0, 0.0});
      count.push_back(0);
    }
    const std::uint32_t k = static_cast<std::uint32_t>(count.size() - 1);
    cluster[order[i]] = k;
    for (int c = 0; c < 3; ++c) sum[3 * k + c] += m.positions[3 * order[i] + c];
    ++count[k];
  }
  // Triangles between three different clusters, each set of three corners
  // once: the two faces of a wall thinner than a cell fall onto the same
  // corners, and drawing both would flicker (the page draws both sides).
  // Rotated so that the smallest index comes first, the winding is kept.
  std::vector<std::pair<std::array<std::uint32_t, 3>, std::array<std::uint32_t, 3>>> keyed;  // (sorted corners, triangle)
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    std::array<std::uint32_t, 3> c = {cluster[m.indices[t]], cluster[m.indices[t + 1]], cluster[m.indices[t + 2]]};
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    std::array<std::uint32_t, 3> key = c;
    std::sort(key.begin(), key.end());
    keyed.emplace_back(key, c);
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::array<std::uint32_t, 3>> tris;
  for (std::size_t i = 0; i < keyed.size(); ++i)
    if (i == 0 || keyed[i].first != keyed[i - 1].first) tris.push_back(keyed[i].second);
  if (tris.empty()) return m;  // smaller than a cell: as read
  // Only the clusters that triangles use, renumbered in order.
  std::vector<std::int64_t> renum(count.size(), -1);
  Mesh out;
  for (const auto& tri : tris)
    for (std::uint32_t k : tri) {
      if (renum[k] < 0) {
        renum[k] = static_cast<std::int64_t>(out.positions.size() / 3);
        for (int c = 0; c < 3; ++c) out.positions.push_back(static_cast<float>(sum[3 * k + c] / count[k]));
      }
      out.indices.push_back(static_cast<std::uint32_t>(renum[k]));
    }
  return out;
}

json encodeMesh(const Mesh& m, const std::string& source, std::size_t triangles_read) {
  const std::size_t nv = m.positions.size() / 3;
  std::array<float, 3> lo, hi;
  lo.fill(std::numeric_limits<float>::infinity());
  hi.fill(-std::numeric_limits<float>::infinity());
  for (std::size_t v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], m.positions[3 * v + c]);
      hi[c] = std::max(hi[c], m.positions[3 * v + c]);
    }
  std::array<double, 3> step;
  for (int c = 0; c < 3; ++c) step[c] = hi[c] > lo[c] ? (static_cast<double>(hi[c]) - lo[c]) / 65535.0 : 1.0;
  std::vector<std::uint16_t> q(3 * nv);
  for (std::size_t v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c)
      q[3 * v + c] = static_cast<std::uint16_t>(std::clamp(std::lround((m.positions[3 * v + c] - lo[c]) / step[c]), 0L, 65535L));
  json out = {{"source", source},
              {"triangles_read", triangles_read},
              {"triangles", m.indices.size() / 3},
              {"origin", {lo[0], lo[1], lo[2]}},
              {"step", {step[0], step[1], step[2]}},
              {"positions", b64(q)}};
  if (nv <= 65536) {
    std::vector<std::uint16_t> idx(m.indices.begin(), m.indices.end());
    out["index_bits"] = 16;
    out["indices"] = b64(idx);
  } else {
    out["index_bits"] = 32;
    out["indices"] = b64(m.indices);
  }
  return out;
}

}  // namespace fulcrum::view::detail
