// fulcrum_trajectory: the same 1 s trajectories in every engine (docs/performance.md).
//
//   fulcrum_trajectory [--robots DIR] [--dt DT] [--json FILE]
//
// Two scenarios, no contact, no joint torques, fixed step DT (default 1 ms):
//   tumble  G1 with a floating base in zero gravity, seeded random joint
//           angles and velocities (|v| <= 1): energy, linear momentum and
//           angular momentum about the CoM are invariants.
//   swing   a generated 16-body chain (fixed base) released from a seeded
//           random pose in gravity: energy is the invariant.
// Every engine runs its own step(); Fulcrum and MuJoCo also run RK4. Each
// final state is measured by the same instrument (Fulcrum's kinetic +
// potential energy and centroidal momentum evaluated at that engine's state),
// so the drifts are comparable; final states are compared with Fulcrum RK4 at
// dt/10 as the reference.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/peers/generated_urdf.h"
#include "bench/peers/peer.h"

using namespace fulcrum;

namespace {

struct Measure {
  double E = 0;
  Vec6 h = Vec6::Zero();
};

Measure measure(const Model& m, Data& d, const peers::CanonicalState& s) {
  VecX q, v;
  peers::fulcrumFromCanonical(m, s, q, v);
  Measure r;
  r.E = kineticEnergy(m, d, q, v) + potentialEnergy(m, d, q);
  r.h = computeCentroidalMomentum(m, d, q, v).m;
  return r;
}

// Distance between two canonical states: max over positions (base position,
// quaternion with the sign aligned, joints) and over velocities.
std::pair<double, double> distance(const peers::CanonicalState& a, const peers::CanonicalState& b) {
  double dq = (a.qj - b.qj).cwiseAbs().maxCoeff(), dv = (a.vj - b.vj).cwiseAbs().maxCoeff();
  dq = std::max(dq, (a.base_pos - b.base_pos).cwiseAbs().maxCoeff());
  const double sgn = a.base_quat.dot(b.base_quat) < 0 ? -1.0 : 1.0;
  dq = std::max(dq, (a.base_quat.coeffs() - sgn * b.base_quat.coeffs()).cwiseAbs().maxCoeff());
  dv = std::max(dv, (a.base_ang_vel - b.base_ang_vel).cwiseAbs().maxCoeff());
  dv = std::max(dv, (a.base_lin_vel - b.base_lin_vel).cwiseAbs().maxCoeff());
  return {dq, dv};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("The same 1 s trajectories in every engine.", "fulcrum_trajectory");
  std::string robots = FULCRUM_SHARED_ROBOTS, json_path;
  double dt = 1e-3;
  app.add_option("--robots", robots, "folder of the shared robots (G1 is used)");
  app.add_option("--dt", dt, "fixed step [s]")->check(CLI::Range(1e-6, 0.1));
  app.add_option("--json", json_path, "write the results as JSON");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "fulcrum_trajectory: error: %s\n", e.what());
    return 2;
  }
  namespace fs = std::filesystem;
  const std::string g1 = robots + "/g1/g1_29dof_rev_1_0.urdf";
  const std::string chain = (fs::temp_directory_path() / ("fulcrum_traj_chain_" + std::to_string(::getpid()) + ".urdf")).string();
  std::ofstream(chain) << peers::generatedUrdf(false, 16);

  struct Scenario {
    std::string name, urdf;
    bool floating;
    Vec3 g;
  };
  std::vector<Scenario> scen;
  if (fs::is_regular_file(g1)) scen.push_back({"tumble (G1 floating, zero gravity)", g1, true, Vec3::Zero()});
  else std::fprintf(stderr, "fulcrum_trajectory: %s absent, tumble skipped\n", g1.c_str());
  scen.push_back({"swing (16-body chain, gravity)", chain, false, Vec3(0, 0, -9.81)});

  nlohmann::json J = nlohmann::json::array();
  const int steps = static_cast<int>(std::lround(1.0 / dt));
  for (const Scenario& sc : scen) {
    Model fm = peers::loadFulcrumModel(sc.urdf, sc.floating);
    fm.gravity = sc.g;
    Data fd(fm);
    peers::PeerSpec spec = peers::specFor(fm, sc.urdf);
    spec.gravity = sc.g;
    std::mt19937_64 rng(42);
    peers::CanonicalState s0 = peers::randomState(fm, rng, 1.0);
    if (!sc.floating) s0.vj.setZero();  // released at rest
    const Measure m0 = measure(fm, fd, s0);

    // Reference: Fulcrum RK4 at dt / 10.
    std::string err;
    auto ref = peers::makePeer("fulcrum", spec, &err);
    ref->setRK4(true);
    ref->setState(s0);
    for (int k = 0; k < 10 * steps; ++k) ref->step(dt / 10);
    const peers::CanonicalState sref = ref->state();
    // Energy scale: |E(0)|, or the kinetic energy in play at the end when
    // larger (a pendulum released at rest has E(0) = potential energy only,
    // whose zero is arbitrary).
    double Escale = std::abs(m0.E);
    {
      VecX q, v;
      peers::fulcrumFromCanonical(fm, sref, q, v);
      Escale = std::max(Escale, kineticEnergy(fm, fd, q, v));
    }
    peers::CanonicalState same[2];  // Fulcrum's own final state, Euler and RK4

    std::printf("\n%s: %d steps of %g s; drift = |x(1 s) - x(0)| / |x(0)|, measured by Fulcrum at each engine's state;\n"
                "distance = max |difference| of positions / velocities to Fulcrum RK4 at dt/10 (ref) and to\n"
                "Fulcrum with the same kind of integrator (same)\n",
                sc.name.c_str(), steps, dt);
    std::printf("%-12s %-66s %9s %9s %9s %9s %9s %9s\n", "engine", "integrator", "E drift", "h drift", "q ref",
                "v ref", "q same", "v same");
    for (const std::string& e : peers::availablePeers()) {
      for (bool rk4 : {false, true}) {
        auto p = peers::makePeer(e, spec, &err);
        if (!p || !(p->capabilities() & peers::kStep)) break;
        if (rk4 && !p->setRK4(true)) break;
        peers::CanonicalState s1;
        try {
          p->setState(s0);
          for (int k = 0; k < steps; ++k) p->step(dt);
          s1 = p->state();
        } catch (const std::exception& ex) {
          std::printf("%-12s %-66s %s\n", e.c_str(), p->integrator().c_str(), ex.what());
          break;
        }
        const Measure m1 = measure(fm, fd, s1);
        const double dE = std::abs(m1.E - m0.E) / Escale;
        const double dh = sc.floating ? (m1.h - m0.h).cwiseAbs().maxCoeff() / m0.h.cwiseAbs().maxCoeff() : NAN;
        const auto [dq, dv] = distance(s1, sref);
        if (e == "fulcrum") same[rk4] = s1;
        const auto [sq, svv] = distance(s1, same[rk4]);
        std::printf("%-12s %-66s %9.2e %9.2e %9.2e %9.2e %9.2e %9.2e\n", e.c_str(), p->integrator().c_str(), dE, dh,
                    dq, dv, sq, svv);
        J.push_back({{"scenario", sc.name}, {"engine", e}, {"integrator", p->integrator()}, {"dt", dt},
                     {"energy_drift", dE}, {"momentum_drift", sc.floating ? nlohmann::json(dh) : nlohmann::json()},
                     {"dist_q", dq}, {"dist_v", dv}, {"same_q", sq}, {"same_v", svv}});
      }
    }
  }
  std::error_code ec;
  fs::remove(chain, ec);
  if (!json_path.empty()) std::ofstream(json_path) << J.dump(2) << "\n";
  return 0;
}
