// A complete C++ consumer of an installed Fulcrum (docs/embedding.md):
//   embed MODEL.urdf SCENARIO.yaml
// 1. loads a URDF with a free-flyer, runs ABA and checks it against RNEA;
// 2. loads a YAML scenario, steps it with its own controller and prints the
//    state hash (the text `fulcrum run` writes to summary.json);
// 3. steps the same scenario's World with an external controller through the
//    step split (step1 -> read sensors, write commands -> step2).
// Built by tests/install/ with find_package(fulcrum 0.2 REQUIRED).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

#include <fulcrum/fulcrum.hpp>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: embed MODEL.urdf SCENARIO.yaml\n");
    return 2;
  }
  try {
    // 1. Rigid-body algorithms: a Model is shared read-only, one Data per thread.
    const fulcrum::Model model = fulcrum::robots::loadUrdf(argv[1], /*floating=*/true);
    fulcrum::Data data(model);
    fulcrum::VecX q = model.neutral(), v = fulcrum::VecX::Zero(model.nv), tau = fulcrum::VecX::Zero(model.nv);
    q[2] = 1.0;
    for (int j = 0; j < model.njoints; ++j) v[model.jointV(j)] = 0.1 * (j + 1);
    const fulcrum::VecX qdd = fulcrum::aba(model, data, q, v, tau);
    const fulcrum::VecX back = fulcrum::rnea(model, data, q, v, qdd);
    double err = 0.0;
    for (int k = 0; k < model.nv; ++k) err = std::max(err, std::abs(back[k] - tau[k]));
    const fulcrum::Force& h = fulcrum::computeCentroidalMomentum(model, data, q, v);
    std::printf("fulcrum %s: %s nq %d nv %d, |rnea(aba(tau)) - tau| = %.3g, |L_G| = %.6g\n", fulcrum::kVersion,
                model.name.c_str(), model.nq, model.nv, err, h.ang().norm());
    if (!(err < 1e-9)) return 1;

    // 2. A scenario with its own controller.
    fulcrum::scenario::Runner run(fulcrum::scenario::loadScenario(argv[2]));
    for (int k = 0; k < 400; ++k)
      if (run.step() != fulcrum::sim::StepStatus::Ok) {
        std::fprintf(stderr, "%s\n", run.world().lastError().c_str());
        return 1;
      }
    std::printf("scenario %s: t = %g s, state_hash %s\n", run.spec().name.c_str(), run.world().state().t,
                fulcrum::io::hex64(run.world().stateHash()).c_str());

    // 3. The same World driven by an external controller: hold every
    //    actuator's command at its current value (a stand-in for a real one).
    fulcrum::sim::World& w = run.world();
    w.setController(nullptr);
    for (int k = 0; k < 400; ++k) {
      w.step1();
      if (w.controlDue()) {
        const fulcrum::SensorReadings& s = w.sensors();
        for (std::size_t a = 0; a < w.actuators().size(); ++a) {
          const int j = w.model().jointIndex(w.actuators()[a].joint);
          if (w.actuators()[a].mode == fulcrum::ActuatorMode::Position) w.setCommand(static_cast<int>(a), s.q[j]);
        }
      }
      if (w.step2() != fulcrum::sim::StepStatus::Ok) {
        std::fprintf(stderr, "%s\n", w.lastError().c_str());
        return 1;
      }
    }
    std::printf("external control: t = %g s, state_hash %s\n", w.state().t, fulcrum::io::hex64(w.stateHash()).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "embed: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
