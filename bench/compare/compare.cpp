// fulcrum_compare: Fulcrum against every peer engine compiled in, on seeded
// random states of one URDF (docs/peers.md).
//
//   fulcrum_compare MODEL.urdf [--floating] [--samples N] [--seed S] [--json FILE]
//
// For each quantity (forward dynamics, inverse dynamics, mass matrix, CoM,
// CoM velocity, linear momentum, angular momentum about the CoM) it prints a
// pairwise matrix over the engines that offer it: the largest absolute
// difference and the largest relative difference rel(row, col) = max|row -
// col| / max|col| over all samples, in the canonical coordinates of peer.h.
// Bad input: one line "fulcrum_compare: error: ..." and exit 1; usage errors
// exit 2.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/peers/peer.h"

using namespace fulcrum;

namespace {

struct Quantity {
  const char* key;
  const char* title;
  unsigned cap;
};
const Quantity kQuantities[] = {
    {"fd", "forward dynamics (nudot)", peers::kFD},
    {"id", "inverse dynamics (generalized force)", peers::kID},
    {"M", "mass matrix", peers::kMassMatrix},
    {"com", "centre of mass", peers::kCoM},
    {"vcom", "CoM velocity", peers::kCoMVel},
    {"p", "linear momentum", peers::kLinMom},
    {"L", "angular momentum about the CoM", peers::kAngMom},
};

[[noreturn]] void fail(const std::string& msg, int code = 1) {
  std::fprintf(stderr, "fulcrum_compare: error: %s\n", msg.c_str());
  std::exit(code);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Compare Fulcrum with the peer engines on seeded random states of one URDF.",
               "fulcrum_compare");
  std::string urdf, json_path;
  bool floating = false;
  int samples = 10;
  std::uint64_t seed = 1;
  app.add_option("MODEL", urdf, "URDF file")->required();
  app.add_flag("--floating", floating, "add a free-flyer base");
  app.add_option("--samples", samples, "number of random states (default 10)")->check(CLI::Range(1, 100000000));
  app.add_option("--seed", seed, "random seed (default 1)");
  app.add_option("--json", json_path, "also write the matrices as JSON to FILE");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    fail(e.what(), 2);
  }

  std::error_code ec;
  if (!std::filesystem::is_regular_file(urdf, ec)) fail("cannot read " + urdf);
  Model fm;
  try {
    fm = peers::loadFulcrumModel(urdf, floating);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  const peers::PeerSpec spec = peers::specFor(fm, urdf);

  std::vector<std::unique_ptr<peers::Peer>> engines;
  std::map<std::string, std::string> skipped;
  for (const std::string& name : peers::availablePeers()) {
    std::string err;
    auto p = peers::makePeer(name, spec, &err);
    if (!p) {
      if (name == "fulcrum") fail(err);
      skipped[name] = err;
      continue;
    }
    if (p->capabilities() & ~peers::kStep) engines.push_back(std::move(p));
    else skipped[name] = "step only (no dynamics quantities)";
  }
  const int ne = static_cast<int>(engines.size());

  // results[q][e][s] (empty when engine e does not offer q)
  std::map<std::string, std::vector<std::vector<MatX>>> res;
  for (const Quantity& q : kQuantities) res[q.key].assign(ne, {});

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  try {
    for (int s = 0; s < samples; ++s) {
      const peers::CanonicalState st = peers::randomState(fm, rng);
      VecX tau = VecX::Zero(fm.nv), acc(fm.nv);
      for (auto& e : engines) e->setState(st);
      MatX M;
      engines[0]->massMatrix(M);  // Fulcrum: scales the torques (O(1) accelerations on every dof)
      for (int k = fm.floating ? 6 : 0; k < fm.nv; ++k) tau[k] = 5.0 * M(k, k) * U(rng);
      for (int k = 0; k < fm.nv; ++k) acc[k] = 2.0 * U(rng);
      for (int e = 0; e < ne; ++e) {
        peers::Peer& P = *engines[e];
        const unsigned c = P.capabilities();
        VecX out;
        MatX Mo;
        if (c & peers::kFD) { P.forwardDynamics(tau, out); res["fd"][e].push_back(out); }
        if (c & peers::kID) { P.inverseDynamics(acc, out); res["id"][e].push_back(out); }
        if (c & peers::kMassMatrix) { P.massMatrix(Mo); res["M"][e].push_back(Mo); }
        if (c & peers::kCoM) res["com"][e].push_back(P.com());
        if (c & peers::kCoMVel) res["vcom"][e].push_back(P.comVelocity());
        if (c & peers::kLinMom) res["p"][e].push_back(P.linearMomentum());
        if (c & peers::kAngMom) res["L"][e].push_back(P.angularMomentum());
      }
    }
  } catch (const std::exception& e) {
    fail(e.what());
  }

  nlohmann::json J;
  J["model"] = urdf;
  J["floating"] = floating;
  J["samples"] = samples;
  J["seed"] = seed;
  J["nv"] = fm.nv;
  J["engines"] = nlohmann::json::array();
  for (auto& e : engines) J["engines"].push_back(e->name());
  J["skipped"] = skipped;
  std::printf("model %s (%s base, nv = %d), %d samples, seed %llu\n", urdf.c_str(), floating ? "floating" : "fixed",
              fm.nv, samples, static_cast<unsigned long long>(seed));
  for (const auto& [k, why] : skipped) std::printf("skipped %s: %s\n", k.c_str(), why.c_str());

  for (const Quantity& q : kQuantities) {
    std::vector<int> idx;
    for (int e = 0; e < ne; ++e)
      if (!res[q.key][e].empty()) idx.push_back(e);
    if (idx.size() < 2) continue;
    const int n = static_cast<int>(idx.size());
    std::vector<std::vector<double>> A(n, std::vector<double>(n, 0.0)), R = A;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int s = 0; s < samples; ++s) {
          const MatX& a = res[q.key][idx[i]][s];
          const MatX& b = res[q.key][idx[j]][s];
          A[i][j] = std::max(A[i][j], peers::absDiff(a, b));
          R[i][j] = std::max(R[i][j], peers::relDiff(a, b));
        }
    nlohmann::json Q;
    Q["title"] = q.title;
    Q["engines"] = nlohmann::json::array();
    for (int i : idx) Q["engines"].push_back(engines[i]->name());
    Q["max_abs"] = A;
    Q["max_rel"] = R;
    J["quantities"][q.key] = Q;
    for (int pass = 0; pass < 2; ++pass) {
      std::printf("\n%s: max %s difference (row vs column%s)\n", q.title, pass ? "relative" : "absolute",
                  pass ? ", / max|column|" : "");
      std::printf("%-10s", "");
      for (int i : idx) std::printf(" %10s", engines[i]->name().c_str());
      std::printf("\n");
      for (int i = 0; i < n; ++i) {
        std::printf("%-10s", engines[idx[i]]->name().c_str());
        for (int j = 0; j < n; ++j) std::printf(" %10.1e", pass ? R[i][j] : A[i][j]);
        std::printf("\n");
      }
    }
  }
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << J.dump(2) << "\n";
    if (!out) fail("cannot write " + json_path);
  }
  return 0;
}
