// The C API against the C++ API it wraps:
//   - fulcrum_aba / rnea / crba / centroidal give the same bits as
//     fulcrum::aba / rnea / crba / computeCentroidalMomentum (the paper's
//     pendulum; the shared G1 with --g1, ctest c_api.parity_g1, skipped
//     when ../shared is absent);
//   - after N steps, fulcrum_sim_state_hash is the state_hash of the summary
//     that scenario::runScenario (what `fulcrum run --duration` runs) writes
//     for the same scenario and duration, and the C++ Runner's hash;
//   - no call on the success path allocates: the algorithms, whole steps, the
//     step split with commands, the sensors and the flat state.
// Usage: fulcrum_c_api_parity_test OUT_DIR. Returns non-zero on failure.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.h"
#include "fulcrum/engine/engine.h"
#include "fulcrum/fulcrum.h"
#include "fulcrum/io/log.h"
#include "fulcrum/robots/urdf_loader.h"
#include "fulcrum/scenario/scenario.h"

namespace {

int g_checks = 0, g_failures = 0;

#define CHECK(cond)                                                                              \
  do {                                                                                           \
    ++g_checks;                                                                                  \
    if (!(cond)) {                                                                               \
      ++g_failures;                                                                              \
      std::fprintf(stderr, "%s:%d: CHECK(%s) failed (last error: %s)\n", __FILE__, __LINE__, #cond, \
                   fulcrum_last_error());                                                        \
    }                                                                                            \
  } while (0)

using fulcrum::VecX;

bool sameBits(const double* a, const double* b, std::size_t n) { return std::memcmp(a, b, n * sizeof(double)) == 0; }

struct Allocations {
  Allocations() {
    fulcrum::test::alloc::count = 0;
    fulcrum::test::alloc::counting = true;
  }
  long stop() {
    fulcrum::test::alloc::counting = false;
    return fulcrum::test::alloc::count.load();
  }
};

void checkAlgorithms(const std::string& label, const std::string& urdf, bool floating, int nstates) {
  char err[512];
  fulcrum_model* cm = fulcrum_model_load_urdf(urdf.c_str(), floating ? 1 : 0, err, sizeof err);
  CHECK(cm != nullptr);
  if (!cm) return;
  const fulcrum::Model model = fulcrum::robots::loadUrdf(urdf, floating);
  fulcrum::Data data(model);
  fulcrum_data* cd = fulcrum_data_new(cm);
  const int nq = model.nq, nv = model.nv;
  CHECK(fulcrum_model_nq(cm) == nq && fulcrum_model_nv(cm) == nv);
  for (int j = 0; j < model.njoints; ++j) {
    CHECK(std::string(fulcrum_model_joint_name(cm, j)) == model.joint_names[j]);
    CHECK(fulcrum_model_joint_qindex(cm, j) == model.jointQ(j));
    CHECK(fulcrum_model_joint_vindex(cm, j) == model.jointV(j));
  }
  CHECK(fulcrum_model_mass(cm) == model.totalMass());

  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  VecX out(nv), M(nv * nv), com(3), vcom(3), hg(6);
  long allocs = 0;
  bool same = true;
  for (int s = 0; s < nstates; ++s) {
    VecX q = model.neutral(), v(nv), tau(nv), a(nv);
    for (int k = 0; k < nq; ++k) q[k] = U(rng);
    if (model.floating) q.segment<4>(3).normalize();
    for (int k = 0; k < nv; ++k) {
      v[k] = U(rng);
      tau[k] = U(rng);
      a[k] = U(rng);
    }
    Allocations counter;
    CHECK(fulcrum_aba(cm, cd, q.data(), v.data(), tau.data(), out.data()) == 0);
    allocs += counter.stop();
    same = same && sameBits(out.data(), fulcrum::aba(model, data, q, v, tau).data(), nv);

    Allocations c2;
    CHECK(fulcrum_rnea(cm, cd, q.data(), v.data(), a.data(), out.data()) == 0);
    allocs += c2.stop();
    same = same && sameBits(out.data(), fulcrum::rnea(model, data, q, v, a).data(), nv);

    Allocations c3;
    CHECK(fulcrum_crba(cm, cd, q.data(), M.data()) == 0);
    allocs += c3.stop();
    const fulcrum::MatX& Mcpp = fulcrum::crba(model, data, q);
    for (int i = 0; i < nv; ++i)
      for (int j = 0; j < nv; ++j) same = same && M[i * nv + j] == Mcpp(i, j);  // row-major

    Allocations c4;
    CHECK(fulcrum_centroidal(cm, cd, q.data(), v.data(), com.data(), vcom.data(), hg.data()) == 0);
    allocs += c4.stop();
    const fulcrum::Force& h = fulcrum::computeCentroidalMomentum(model, data, q, v);
    same = same && sameBits(com.data(), data.com.data(), 3) && sameBits(vcom.data(), data.vcom.data(), 3) &&
           sameBits(hg.data(), h.m.data(), 6);
  }
  if (!same || allocs) std::fprintf(stderr, "%s: same bits %d, allocations %ld\n", label.c_str(), same, allocs);
  CHECK(same);
  CHECK(allocs == 0);
  fulcrum_data_free(cd);
  fulcrum_model_free(cm);
}

std::string cHash(const fulcrum_sim* s) {
  char h[FULCRUM_HASH_SIZE] = {0};
  CHECK(fulcrum_sim_state_hash(s, h, sizeof h) == 0);
  return h;
}

// The C sim after the steps of `fulcrum run --duration D` against the summary
// runScenario writes, and against the C++ Runner.
void checkHash(const std::string& path, double duration, const std::string& out_dir) {
  fulcrum::scenario::ScenarioSpec spec = fulcrum::scenario::loadScenario(path);
  fulcrum::scenario::setDuration(spec, duration);
  const long n = spec.steps;
  fulcrum::scenario::RunOptions opt;
  opt.out_dir = out_dir + "/" + spec.name;
  opt.quiet = true;
  opt.write_log = false;
  std::filesystem::create_directories(opt.out_dir);
  const fulcrum::scenario::RunResult res = fulcrum::scenario::runScenario(spec, opt);
  CHECK(res.error.empty());
  CHECK(res.last_step == n);
  CHECK(res.summary.find(res.state_hash) != std::string::npos);

  fulcrum::scenario::Runner runner(spec);
  for (long k = 0; k < n; ++k)
    if (runner.step() != fulcrum::sim::StepStatus::Ok) break;

  fulcrum_sim* s = fulcrum_sim_load(path.c_str(), nullptr, 0);
  CHECK(s != nullptr);
  if (!s) return;
  CHECK(fulcrum_sim_step(s, n) == 0);
  CHECK(fulcrum_sim_step_count(s) == n);
  const std::string h = cHash(s);
  std::printf("%s, %ld steps: C %s, summary.json %s, Runner %s\n", spec.name.c_str(), n, h.c_str(),
              res.state_hash.c_str(), fulcrum::io::hex64(runner.world().stateHash()).c_str());
  CHECK(h == res.state_hash);
  CHECK(h == fulcrum::io::hex64(runner.world().stateHash()));
  fulcrum_sim_free(s);
}

void checkNoAllocationWhenStepping(const std::string& path) {
  fulcrum_sim* s = fulcrum_sim_load(path.c_str(), nullptr, 0);
  CHECK(s != nullptr);
  if (!s) return;
  const long size = fulcrum_sim_state_size(s);
  std::vector<double> state(static_cast<std::size_t>(size)), q(8), v(7), w(6), x(3);
  double fn = 0.0;
  int valid = 0, status = 0, npts = 0;
  CHECK(fulcrum_sim_step(s, 10) == 0);  // warm up
  Allocations counter;
  bool ok = fulcrum_sim_step(s, 200) == 0;
  ok = ok && fulcrum_sim_set_external_control(s, 1) == 0;
  for (int k = 0; k < 200 && ok; ++k) {
    ok = ok && fulcrum_sim_step1(s) == 0;
    if (fulcrum_sim_control_due(s) == 1) {
      ok = ok && fulcrum_sim_encoders(s, q.data(), v.data()) == 0;
      ok = ok && fulcrum_sim_imu(s, w.data(), x.data()) == 0;
      ok = ok && fulcrum_sim_ft(s, 0, w.data(), x.data(), x.data(), &fn, &valid) == 0;
      ok = ok && fulcrum_sim_set_command(s, 0, -60.0 * q[0] - 6.0 * v[0], 0.0) == 0;
    }
    ok = ok && fulcrum_sim_step2(s) == 0;
    ok = ok && fulcrum_sim_sole_wrench(s, 0, w.data(), x.data(), &fn, &status, &npts) == 0;
    ok = ok && fulcrum_sim_get_state(s, q.data(), v.data()) == 0;
  }
  const long allocs = counter.stop();
  CHECK(ok);
  if (allocs) std::fprintf(stderr, "%s: %ld allocations while stepping\n", path.c_str(), allocs);
  CHECK(allocs == 0);
  Allocations c2;
  CHECK(fulcrum_sim_get_full_state(s, state.data(), state.size()) == 0);
  const long get_allocs = c2.stop();
  Allocations c3;
  CHECK(fulcrum_sim_set_full_state(s, state.data(), state.size()) == 0);
  const long set_allocs = c3.stop();
  char hash[FULCRUM_HASH_SIZE];
  Allocations c4;
  for (int k = 0; k < 100; ++k) CHECK(fulcrum_sim_state_hash(s, hash, sizeof hash) == 0);
  const long hash_allocs = c4.stop();
  std::printf("allocations: get_full_state %ld, set_full_state %ld, 100 state hashes %ld\n", get_allocs, set_allocs,
              hash_allocs);
  CHECK(get_allocs == 0);
  CHECK(set_allocs == 0);  // World::setState reads into a preallocated state
  CHECK(hash_allocs == 0);  // the hash text is written in place
  CHECK(std::string(hash) == cHash(s));  // the text itself is checked against the C++ hex64 in checkHash
  fulcrum_sim_free(s);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--g1") {
    // The shared G1 (../shared/robots): its own ctest (c_api.parity_g1), 77 =
    // skipped when the robots are absent, a failure under CI=true.
    const std::string g1 = std::string(FULCRUM_SHARED_ROBOTS) + "/g1/g1_29dof_rev_1_0.urdf";
    if (!std::filesystem::exists(g1)) {
      const char* ci = std::getenv("CI");
      std::fprintf(stderr, "%s absent: the G1 checks are skipped\n", g1.c_str());
      return ci && std::string(ci) == "true" ? 1 : 77;
    }
    try {
      checkAlgorithms("g1 floating", g1, true, 50);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "exception: %s\n", e.what());
      return 1;
    }
    std::printf("%d checks, %d failed\n", g_checks, g_failures);
    return g_failures == 0 && g_checks > 0 ? 0 : 1;
  }
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR | --g1\n", argv[0]);
    return 2;
  }
  const std::string out = argv[1];
  const std::string src = FULCRUM_SOURCE_DIR;
  const std::string data = FULCRUM_C_TEST_DATA;
  try {
    const std::string pendulum = src + "/robots/models/paper_pendulum.urdf";
    checkAlgorithms("pendulum fixed", pendulum, false, 20);
    checkAlgorithms("pendulum floating", pendulum, true, 20);

    checkHash(src + "/scenarios/pendulum_free_fall_2dof.yaml", 0.3, out);
    checkHash(data + "/pendulum_hold.yaml", 0.6, out);  // through the push at 0.5 s
    checkHash(src + "/scenarios/humanoid_push_one_leg.yaml", 0.05, out);

    checkNoAllocationWhenStepping(data + "/pendulum_hold.yaml");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "exception: %s\n", e.what());
    return 1;
  }
  std::printf("%d checks, %d failed\n", g_checks, g_failures);
  return g_failures == 0 ? 0 : 1;
}
