// The C API (bindings/c/include/fulcrum/fulcrum.h) over the C++ engine, the
// simulator and the YAML scenario runner. No C++ type or exception crosses
// the boundary: every entry point catches everything and reports it through
// the thread-local last error. The handles own preallocated buffers: the
// caller's arrays are copied into them (Eigen::Map), so no call allocates on
// its success path.
#include "fulcrum/fulcrum.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "fulcrum/engine/engine.h"
#include "fulcrum/engine/inputs.h"
#include "fulcrum/io/log.h"
#include "fulcrum/robots/urdf_loader.h"
#include "fulcrum/scenario/scenario.h"
#include "fulcrum/sim/world.h"
#include "fulcrum/version.h"

using fulcrum::Data;
using fulcrum::Force;
using fulcrum::Model;
using fulcrum::VecX;
using fulcrum::Vec3;

struct fulcrum_model {
  Model owned;                    // the loaded model (unused for a sim's model)
  const Model* m = nullptr;       // &owned, or the sim's world model
  bool borrowed = false;          // belongs to a sim
};

struct fulcrum_data {
  explicit fulcrum_data(const fulcrum_model* owner)
      : owner(owner), data(*owner->m), q(owner->m->nq), v(owner->m->nv), u(owner->m->nv) {}
  const fulcrum_model* owner;     // the model the buffers were sized for
  Data data;
  VecX q, v, u;                   // copies of the caller's inputs
};

struct fulcrum_sim {
  std::unique_ptr<fulcrum::scenario::Runner> runner;
  fulcrum_model model;            // borrowed view of the world's model
};

namespace {

thread_local std::string g_error;

int fail(const char* where, const char* what) noexcept {
  try {
    g_error.assign(where);
    g_error += ": ";
    g_error += what;
  } catch (...) {
    // Out of memory while reporting: keep whatever fits.
  }
  std::replace(g_error.begin(), g_error.end(), '\n', ' ');  // one line
  return FULCRUM_ERROR;
}

int fail(const char* where, const std::string& what) noexcept { return fail(where, what.c_str()); }

// Runs f, turning every exception into a failure status.
template <class F>
int guarded(const char* where, F&& f) noexcept {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    return fail(where, "out of memory");
  } catch (const std::exception& e) {
    return fail(where, e.what());
  } catch (...) {
    return fail(where, "unknown C++ exception");
  }
}

// Runs f, turning every exception into `fallback` with the message.
template <class T, class F>
T guard(const char* where, T fallback, F&& f) noexcept {
  try {
    return f();
  } catch (const std::exception& e) {
    fail(where, e.what());
  } catch (...) {
    fail(where, "unknown C++ exception");
  }
  return fallback;
}

void copyError(char* err, std::size_t err_size) {
  if (!err || err_size == 0) return;
  const std::size_t n = std::min(err_size - 1, g_error.size());
  std::memcpy(err, g_error.data(), n);
  err[n] = '\0';
}

// Copies a fixed-size vector into the caller's array.
template <class D>
void put(double* out, const Eigen::MatrixBase<D>& x) {
  for (Eigen::Index k = 0; k < x.size(); ++k) out[k] = x[k];
}

// Checks an input array: not NULL, finite (the shared fulcrum::checkFinite).
int checkArray(const char* where, const char* name, const double* x, int n) {
  if (!x && n > 0) return fail(where, std::string(name) + " is NULL");
  const std::string e = fulcrum::checkFinite(name, x, n);
  if (!e.empty()) return fail(where, e);
  return FULCRUM_OK;
}

int checkModelData(const char* where, const fulcrum_model* m, const fulcrum_data* d) {
  if (!m) return fail(where, "model is NULL");
  if (!d) return fail(where, "data is NULL");
  if (d->owner != m)
    return fail(where, "data was made for another model (fulcrum_data_new(model) gives one for this model)");
  return FULCRUM_OK;
}

// A configuration: not NULL, and the check every binding shares (fulcrum::checkConfiguration).
int checkQ(const char* where, const Model& model, const double* q) {
  if (!q) return fail(where, "q is NULL");
  const std::string e = fulcrum::checkConfiguration(model, "q", q);
  if (!e.empty()) return fail(where, e);
  return FULCRUM_OK;
}

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

int checkSim(const char* where, const fulcrum_sim* s) {
  if (!s || !s->runner) return fail(where, "sim is NULL");
  return FULCRUM_OK;
}

const fulcrum::sim::World& worldOf(const fulcrum_sim* s) { return s->runner->world(); }
fulcrum::sim::World& worldOf(fulcrum_sim* s) { return s->runner->world(); }

int diverged(const char* where, const std::string& what) {
  fail(where, what);
  return FULCRUM_DIVERGED;
}

// One Runner::step(): it throws SimulationError today and will return a
// sim::StepStatus (message in World::lastError()); both are handled.
template <class R>
int runnerStep(R& r) {
  if constexpr (std::is_void_v<decltype(r.step())>) {
    try {
      r.step();
    } catch (const fulcrum::sim::SimulationError& e) {
      return diverged("fulcrum_sim_step", e.what());
    }
    return FULCRUM_OK;
  } else {
    if (r.step() != fulcrum::sim::StepStatus::Ok) return diverged("fulcrum_sim_step", r.world().lastError());
    return FULCRUM_OK;
  }
}

bool badActuator(const char* where, const fulcrum_sim* s, int i) {
  if (checkSim(where, s)) return true;
  const int n = static_cast<int>(worldOf(s).actuators().size());
  if (i < 0 || i >= n) {
    fail(where, "actuator index " + std::to_string(i) + " out of range [0, " + std::to_string(n) + ")");
    return true;
  }
  return false;
}

bool badSole(const char* where, const fulcrum_sim* s, int k) {
  if (checkSim(where, s)) return true;
  const int n = static_cast<int>(worldOf(s).contact().soles().size());
  if (k < 0 || k >= n) {
    fail(where, "sole index " + std::to_string(k) + " out of range [0, " + std::to_string(n) + ")");
    return true;
  }
  return false;
}

bool badGeometry(const char* where, const fulcrum_sim* s, int g) {
  if (checkSim(where, s)) return true;
  const int n = static_cast<int>(worldOf(s).contact().geometries().size());
  if (g < 0 || g >= n) {
    fail(where, "geometry index " + std::to_string(g) + " out of range [0, " + std::to_string(n) + ")");
    return true;
  }
  return false;
}

int step2(fulcrum_sim* s, const char* where) {
  if (s->runner->step2() != fulcrum::sim::StepStatus::Ok) return diverged(where, s->runner->lastError());
  return FULCRUM_OK;
}

}  // namespace

extern "C" {

const char* fulcrum_version(void) { return FULCRUM_VERSION_STRING; }

const char* fulcrum_last_error(void) { return g_error.c_str(); }

const char* fulcrum_contact_status_name(int status) {
  using fulcrum::sim::FootContact;
  if (status < 0 || status > static_cast<int>(FootContact::Partial)) return "unknown";
  return fulcrum::sim::footContactName(static_cast<FootContact>(status));
}

// ---- models -------------------------------------------------------------------

fulcrum_model* fulcrum_model_load_urdf(const char* path, int floating, char* err, size_t err_size) {
  fulcrum_model* out = nullptr;
  const int r = guarded("fulcrum_model_load_urdf", [&] {
    if (!path) return fail("fulcrum_model_load_urdf", "path is NULL");
    auto h = std::make_unique<fulcrum_model>();
    h->owned = fulcrum::robots::loadUrdfFile(path, fulcrum::robots::UrdfOptions{floating != 0}).model;
    h->m = &h->owned;
    out = h.release();
    return FULCRUM_OK;
  });
  if (r != FULCRUM_OK) {
    copyError(err, err_size);
    return nullptr;
  }
  if (err && err_size) err[0] = '\0';
  return out;
}

void fulcrum_model_free(fulcrum_model* m) {
  if (m && !m->borrowed) delete m;
}

int fulcrum_model_nq(const fulcrum_model* m) {
  if (!m) return fail("fulcrum_model_nq", "model is NULL"), -1;
  return m->m->nq;
}

int fulcrum_model_nv(const fulcrum_model* m) {
  if (!m) return fail("fulcrum_model_nv", "model is NULL"), -1;
  return m->m->nv;
}

int fulcrum_model_nbodies(const fulcrum_model* m) {
  if (!m) return fail("fulcrum_model_nbodies", "model is NULL"), -1;
  return m->m->nb;
}

int fulcrum_model_floating(const fulcrum_model* m) {
  if (!m) return fail("fulcrum_model_floating", "model is NULL"), -1;
  return m->m->floating ? 1 : 0;
}

int fulcrum_model_njoints(const fulcrum_model* m) {
  if (!m) return fail("fulcrum_model_njoints", "model is NULL"), -1;
  return m->m->njoints;
}

const char* fulcrum_model_joint_name(const fulcrum_model* m, int j) {
  return guard<const char*>("fulcrum_model_joint_name", nullptr, [&]() -> const char* {
    if (!m) return fail("fulcrum_model_joint_name", "model is NULL"), nullptr;
    if (j < 0 || j >= m->m->njoints)
      return fail("fulcrum_model_joint_name", "joint index " + std::to_string(j) + " out of range [0, " + std::to_string(m->m->njoints) + ")"), nullptr;
    return m->m->joint_names[static_cast<std::size_t>(j)].c_str();
  });
}

int fulcrum_model_joint_qindex(const fulcrum_model* m, int j) {
  return guard<int>("fulcrum_model_joint_qindex", -1, [&]() -> int {
    if (!m) return fail("fulcrum_model_joint_qindex", "model is NULL"), -1;
    if (j < 0 || j >= m->m->njoints)
      return fail("fulcrum_model_joint_qindex", "joint index " + std::to_string(j) + " out of range [0, " + std::to_string(m->m->njoints) + ")"), -1;
    return m->m->jointQ(j);
  });
}

int fulcrum_model_joint_vindex(const fulcrum_model* m, int j) {
  return guard<int>("fulcrum_model_joint_vindex", -1, [&]() -> int {
    if (!m) return fail("fulcrum_model_joint_vindex", "model is NULL"), -1;
    if (j < 0 || j >= m->m->njoints)
      return fail("fulcrum_model_joint_vindex", "joint index " + std::to_string(j) + " out of range [0, " + std::to_string(m->m->njoints) + ")"), -1;
    return m->m->jointV(j);
  });
}

int fulcrum_model_joint_index(const fulcrum_model* m, const char* name) {
  return guard<int>("fulcrum_model_joint_index", -1, [&]() -> int {
    if (!m) return fail("fulcrum_model_joint_index", "model is NULL"), -1;
    if (!name) return fail("fulcrum_model_joint_index", "name is NULL"), -1;
    for (int j = 0; j < m->m->njoints; ++j)
      if (m->m->joint_names[static_cast<std::size_t>(j)] == name) return j;
    return fail("fulcrum_model_joint_index", std::string("no movable joint named '") + name + "'"), -1;
  });
}

double fulcrum_model_mass(const fulcrum_model* m) {
  if (!m) return fail("fulcrum_model_mass", "model is NULL"), std::numeric_limits<double>::quiet_NaN();
  return m->m->totalMass();
}

int fulcrum_model_gravity(const fulcrum_model* m, double g[3]) {
  return guard<int>("fulcrum_model_gravity", FULCRUM_ERROR, [&]() -> int {
    if (!m) return fail("fulcrum_model_gravity", "model is NULL");
    if (!g) return fail("fulcrum_model_gravity", "g is NULL");
    for (int k = 0; k < 3; ++k) g[k] = m->m->gravity[k];
    return FULCRUM_OK;
  });
}

int fulcrum_model_set_gravity(fulcrum_model* m, const double g[3]) {
  return guarded("fulcrum_model_set_gravity", [&] {
    if (!m) return fail("fulcrum_model_set_gravity", "model is NULL");
    if (!g) return fail("fulcrum_model_set_gravity", "g is NULL");
    if (m->borrowed)
      return fail("fulcrum_model_set_gravity", "the model of a simulation is read-only (set physics.gravity in its scenario)");
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(g[k])) return fail("fulcrum_model_set_gravity", "g[" + std::to_string(k) + "] is not finite");
    m->owned.gravity = Vec3(g[0], g[1], g[2]);
    return FULCRUM_OK;
  });
}

int fulcrum_model_neutral(const fulcrum_model* m, double* q) {
  return guarded("fulcrum_model_neutral", [&] {
    if (!m) return fail("fulcrum_model_neutral", "model is NULL");
    if (!q) return fail("fulcrum_model_neutral", "q is NULL");
    Eigen::Map<VecX>(q, m->m->nq) = m->m->neutral();
    return FULCRUM_OK;
  });
}

// ---- data and algorithms ---------------------------------------------------------

fulcrum_data* fulcrum_data_new(const fulcrum_model* m) {
  fulcrum_data* out = nullptr;
  guarded("fulcrum_data_new", [&] {
    if (!m) return fail("fulcrum_data_new", "model is NULL");
    out = new fulcrum_data(m);
    return FULCRUM_OK;
  });
  return out;
}

void fulcrum_data_free(fulcrum_data* d) { delete d; }

int fulcrum_aba(const fulcrum_model* m, fulcrum_data* d, const double* q, const double* v, const double* tau, double* qdd) {
  static const char* where = "fulcrum_aba";
  return guarded(where, [&] {
    if (int r = checkModelData(where, m, d)) return r;
    const Model& model = *m->m;
    if (int r = checkQ(where, model, q)) return r;
    if (int r = checkArray(where, "v", v, model.nv)) return r;
    if (int r = checkArray(where, "tau", tau, model.nv)) return r;
    if (!qdd) return fail(where, "qdd is NULL");
    d->q = Eigen::Map<const VecX>(q, model.nq);
    d->v = Eigen::Map<const VecX>(v, model.nv);
    d->u = Eigen::Map<const VecX>(tau, model.nv);
    Eigen::Map<VecX>(qdd, model.nv) = fulcrum::aba(model, d->data, d->q, d->v, d->u);
    return FULCRUM_OK;
  });
}

int fulcrum_rnea(const fulcrum_model* m, fulcrum_data* d, const double* q, const double* v, const double* a, double* tau) {
  static const char* where = "fulcrum_rnea";
  return guarded(where, [&] {
    if (int r = checkModelData(where, m, d)) return r;
    const Model& model = *m->m;
    if (int r = checkQ(where, model, q)) return r;
    if (int r = checkArray(where, "v", v, model.nv)) return r;
    if (int r = checkArray(where, "a", a, model.nv)) return r;
    if (!tau) return fail(where, "tau is NULL");
    d->q = Eigen::Map<const VecX>(q, model.nq);
    d->v = Eigen::Map<const VecX>(v, model.nv);
    d->u = Eigen::Map<const VecX>(a, model.nv);
    Eigen::Map<VecX>(tau, model.nv) = fulcrum::rnea(model, d->data, d->q, d->v, d->u);
    return FULCRUM_OK;
  });
}

int fulcrum_crba(const fulcrum_model* m, fulcrum_data* d, const double* q, double* M) {
  static const char* where = "fulcrum_crba";
  return guarded(where, [&] {
    if (int r = checkModelData(where, m, d)) return r;
    const Model& model = *m->m;
    if (int r = checkQ(where, model, q)) return r;
    if (!M) return fail(where, "M is NULL");
    d->q = Eigen::Map<const VecX>(q, model.nq);
    Eigen::Map<RowMajor>(M, model.nv, model.nv) = fulcrum::crba(model, d->data, d->q);
    return FULCRUM_OK;
  });
}

int fulcrum_centroidal(const fulcrum_model* m, fulcrum_data* d, const double* q, const double* v, double com[3],
                       double vcom[3], double hg[6]) {
  static const char* where = "fulcrum_centroidal";
  return guarded(where, [&] {
    if (int r = checkModelData(where, m, d)) return r;
    const Model& model = *m->m;
    if (int r = checkQ(where, model, q)) return r;
    if (int r = checkArray(where, "v", v, model.nv)) return r;
    d->q = Eigen::Map<const VecX>(q, model.nq);
    d->v = Eigen::Map<const VecX>(v, model.nv);
    const Force& h = fulcrum::computeCentroidalMomentum(model, d->data, d->q, d->v);
    if (com) put(com, d->data.com);
    if (vcom) put(vcom, d->data.vcom);
    if (hg) put(hg, h.m);
    return FULCRUM_OK;
  });
}

// ---- simulations -------------------------------------------------------------------

fulcrum_sim* fulcrum_sim_load(const char* scenario_path, char* err, size_t err_size) {
  fulcrum_sim* out = nullptr;
  const int r = guarded("fulcrum_sim_load", [&] {
    if (!scenario_path) return fail("fulcrum_sim_load", "scenario_path is NULL");
    auto s = std::make_unique<fulcrum_sim>();
    s->runner = std::make_unique<fulcrum::scenario::Runner>(fulcrum::scenario::loadScenario(scenario_path));
    fulcrum::scenario::Runner& r = *s->runner;
    const fulcrum::sim::World& w = r.world();
    const Model& wm = w.model();
    s->model.m = &wm;
    s->model.borrowed = true;
    out = s.release();
    return FULCRUM_OK;
  });
  if (r != FULCRUM_OK) {
    copyError(err, err_size);
    return nullptr;
  }
  if (err && err_size) err[0] = '\0';
  return out;
}

void fulcrum_sim_free(fulcrum_sim* s) { delete s; }

const fulcrum_model* fulcrum_sim_model(const fulcrum_sim* s) {
  if (checkSim("fulcrum_sim_model", s)) return nullptr;
  return &s->model;
}

int fulcrum_sim_step(fulcrum_sim* s, long n) {
  static const char* where = "fulcrum_sim_step";
  return guarded(where, [&] {
    if (int r = checkSim(where, s)) return r;
    if (n < 0) return fail(where, "n = " + std::to_string(n) + " is negative");
    long k = 0;
    // A step opened by fulcrum_sim_step1 is finished first.
    if (n > 0 && worldOf(s).step1Pending()) {
      if (int r = step2(s, where)) return r;
      ++k;
    }
    for (; k < n; ++k)
      if (int r = runnerStep(*s->runner)) return r;
    return FULCRUM_OK;
  });
}

int fulcrum_sim_step1(fulcrum_sim* s) {
  static const char* where = "fulcrum_sim_step1";
  return guarded(where, [&] {
    if (int r = checkSim(where, s)) return r;
    s->runner->step1();
    return FULCRUM_OK;
  });
}

int fulcrum_sim_step2(fulcrum_sim* s) {
  static const char* where = "fulcrum_sim_step2";
  return guarded(where, [&] {
    if (int r = checkSim(where, s)) return r;
    return step2(s, where);
  });
}

int fulcrum_sim_control_due(const fulcrum_sim* s) {
  if (checkSim("fulcrum_sim_control_due", s)) return -1;
  return worldOf(s).controlDue() ? 1 : 0;
}

int fulcrum_sim_set_external_control(fulcrum_sim* s, int on) {
  return guard<int>("fulcrum_sim_set_external_control", FULCRUM_ERROR, [&]() -> int {
    if (int r = checkSim("fulcrum_sim_set_external_control", s)) return r;
    s->runner->setExternalControl(on != 0);
    return FULCRUM_OK;
  });
}

long fulcrum_sim_step_count(const fulcrum_sim* s) {
  if (checkSim("fulcrum_sim_step_count", s)) return -1;
  return worldOf(s).state().step;
}

long fulcrum_sim_planned_steps(const fulcrum_sim* s) {
  if (checkSim("fulcrum_sim_planned_steps", s)) return -1;
  return s->runner->plannedSteps();
}

double fulcrum_sim_time(const fulcrum_sim* s) {
  if (checkSim("fulcrum_sim_time", s)) return std::numeric_limits<double>::quiet_NaN();
  return worldOf(s).state().t;
}

double fulcrum_sim_dt(const fulcrum_sim* s) {
  if (checkSim("fulcrum_sim_dt", s)) return std::numeric_limits<double>::quiet_NaN();
  return worldOf(s).config().dt;
}

int fulcrum_sim_control_every(const fulcrum_sim* s) {
  if (checkSim("fulcrum_sim_control_every", s)) return -1;
  return worldOf(s).config().control_every;
}

int fulcrum_sim_get_state(const fulcrum_sim* s, double* q, double* v) {
  return guard<int>("fulcrum_sim_get_state", FULCRUM_ERROR, [&]() -> int {
    if (int r = checkSim("fulcrum_sim_get_state", s)) return r;
    const fulcrum::sim::SimState& st = worldOf(s).state();
    if (q) Eigen::Map<VecX>(q, st.q.size()) = st.q;
    if (v) Eigen::Map<VecX>(v, st.v.size()) = st.v;
    return FULCRUM_OK;
  });
}

int fulcrum_sim_state_hash(const fulcrum_sim* s, char* out, size_t size) {
  static const char* where = "fulcrum_sim_state_hash";
  return guarded(where, [&] {
    if (int r = checkSim(where, s)) return r;
    if (!out) return fail(where, "out is NULL");
    if (size < FULCRUM_HASH_SIZE) {
      if (size > 0) out[0] = '\0';
      return fail(where, "buffer of " + std::to_string(size) + " bytes, the hash needs " + std::to_string(FULCRUM_HASH_SIZE));
    }
    static_assert(FULCRUM_HASH_SIZE == fulcrum::io::kHex64Size);
    fulcrum::io::hex64(worldOf(s).stateHash(), out);  // in place: no allocation
    return FULCRUM_OK;
  });
}

long fulcrum_sim_state_size(const fulcrum_sim* s) {
  if (checkSim("fulcrum_sim_state_size", s)) return -1;
  return static_cast<long>(worldOf(s).stateSize());
}

int fulcrum_sim_get_full_state(const fulcrum_sim* s, double* out, size_t size) {
  static const char* where = "fulcrum_sim_get_full_state";
  return guarded(where, [&] {
    if (int r = checkSim(where, s)) return r;
    if (!out) return fail(where, "out is NULL");
    const std::size_t n = worldOf(s).stateSize();
    if (size != n) return fail(where, "size " + std::to_string(size) + ", the state has " + std::to_string(n) + " entries");
    worldOf(s).getState(out);
    return FULCRUM_OK;
  });
}

int fulcrum_sim_set_full_state(fulcrum_sim* s, const double* in, size_t size) {
  static const char* where = "fulcrum_sim_set_full_state";
  return guarded(where, [&] {
    if (int r = checkSim(where, s)) return r;
    if (!in) return fail(where, "in is NULL");
    fulcrum::sim::World& w = worldOf(s);
    if (!w.setState(in, size)) return fail(where, w.lastError());
    return FULCRUM_OK;
  });
}

// ---- actuators and commands ---------------------------------------------------------

int fulcrum_sim_nactuators(const fulcrum_sim* s) {
  if (checkSim("fulcrum_sim_nactuators", s)) return -1;
  return static_cast<int>(worldOf(s).actuators().size());
}

const char* fulcrum_sim_actuator_name(const fulcrum_sim* s, int i) {
  return guard<const char*>("fulcrum_sim_actuator_name", nullptr, [&]() -> const char* {
    if (badActuator("fulcrum_sim_actuator_name", s, i)) return nullptr;
    return worldOf(s).actuators()[static_cast<std::size_t>(i)].joint.c_str();
  });
}

int fulcrum_sim_actuator_joint(const fulcrum_sim* s, int i) {
  return guard<int>("fulcrum_sim_actuator_joint", -1, [&]() -> int {
    if (badActuator("fulcrum_sim_actuator_joint", s, i)) return -1;
    return worldOf(s).model().jointIndex(worldOf(s).actuators()[static_cast<std::size_t>(i)].joint);
  });
}

int fulcrum_sim_actuator_mode(const fulcrum_sim* s, int i) {
  return guard<int>("fulcrum_sim_actuator_mode", -1, [&]() -> int {
    if (badActuator("fulcrum_sim_actuator_mode", s, i)) return -1;
    return static_cast<int>(worldOf(s).actuators()[static_cast<std::size_t>(i)].mode);
  });
}

int fulcrum_sim_set_command(fulcrum_sim* s, int i, double value, double rate) {
  return guard<int>("fulcrum_sim_set_command", FULCRUM_ERROR, [&]() -> int {
    static const char* where = "fulcrum_sim_set_command";
    if (badActuator(where, s, i)) return FULCRUM_ERROR;
    if (!std::isfinite(value)) return fail(where, "value is not finite (" + fulcrum::formatNumber(value) + ")");
    if (!std::isfinite(rate)) return fail(where, "rate is not finite (" + fulcrum::formatNumber(rate) + ")");
    if (!worldOf(s).setCommand(i, value, rate)) return fail(where, "rejected by the world");
    return FULCRUM_OK;
  });
}

int fulcrum_sim_set_commands(fulcrum_sim* s, const double* values, const double* rates, int n) {
  return guard<int>("fulcrum_sim_set_commands", FULCRUM_ERROR, [&]() -> int {
    static const char* where = "fulcrum_sim_set_commands";
    if (int r = checkSim(where, s)) return r;
    fulcrum::sim::World& w = worldOf(s);
    const int na = static_cast<int>(w.actuators().size());
    if (n != na) return fail(where, "n = " + std::to_string(n) + ", the sim has " + std::to_string(na) + " actuators");
    if (int r = checkArray(where, "values", values, n)) return r;
    if (rates)
      if (int r = checkArray(where, "rates", rates, n)) return r;
    fulcrum::Commands& c = w.commands();
    for (int i = 0; i < n; ++i) {
      c.value[static_cast<std::size_t>(i)] = values[i];
      c.rate[static_cast<std::size_t>(i)] = rates ? rates[i] : 0.0;
    }
    return FULCRUM_OK;
  });
}

int fulcrum_sim_get_commands(const fulcrum_sim* s, double* values, double* rates, int n) {
  return guard<int>("fulcrum_sim_get_commands", FULCRUM_ERROR, [&]() -> int {
    static const char* where = "fulcrum_sim_get_commands";
    if (int r = checkSim(where, s)) return r;
    const fulcrum::sim::World& w = worldOf(s);
    const int na = static_cast<int>(w.actuators().size());
    if (n != na) return fail(where, "n = " + std::to_string(n) + ", the sim has " + std::to_string(na) + " actuators");
    const fulcrum::Commands& c = w.commands();
    for (int i = 0; i < n; ++i) {
      if (values) values[i] = c.value[static_cast<std::size_t>(i)];
      if (rates) rates[i] = c.rate[static_cast<std::size_t>(i)];
    }
    return FULCRUM_OK;
  });
}

int fulcrum_sim_joint_torques(const fulcrum_sim* s, double* tau) {
  return guard<int>("fulcrum_sim_joint_torques", FULCRUM_ERROR, [&]() -> int {
    static const char* where = "fulcrum_sim_joint_torques";
    if (int r = checkSim(where, s)) return r;
    if (!tau) return fail(where, "tau is NULL");
    const VecX& t = worldOf(s).jointTorques();
    Eigen::Map<VecX>(tau, t.size()) = t;
    return FULCRUM_OK;
  });
}

// ---- sensors and contact --------------------------------------------------------------

int fulcrum_sim_nsoles(const fulcrum_sim* s) {
  if (checkSim("fulcrum_sim_nsoles", s)) return -1;
  return static_cast<int>(worldOf(s).contact().soles().size());
}

const char* fulcrum_sim_sole_name(const fulcrum_sim* s, int k) {
  return guard<const char*>("fulcrum_sim_sole_name", nullptr, [&]() -> const char* {
    if (badSole("fulcrum_sim_sole_name", s, k)) return nullptr;
    return worldOf(s).contact().soles()[static_cast<std::size_t>(k)].spec.name.c_str();
  });
}

double fulcrum_sim_sensor_time(const fulcrum_sim* s) {
  if (checkSim("fulcrum_sim_sensor_time", s)) return std::numeric_limits<double>::quiet_NaN();
  return worldOf(s).sensors().t;
}

int fulcrum_sim_ft(const fulcrum_sim* s, int k, double wrench[6], double zmp_sole[3], double zmp_world[3],
                   double* normal_force, int* zmp_valid) {
  return guard<int>("fulcrum_sim_ft", FULCRUM_ERROR, [&]() -> int {
    static const char* where = "fulcrum_sim_ft";
    if (badSole(where, s, k)) return FULCRUM_ERROR;
    const fulcrum::SensorReadings& r = worldOf(s).sensors();
    if (static_cast<std::size_t>(k) >= r.ft.size()) return fail(where, "no force/torque reading yet (step the sim first)");
    const fulcrum::ForceTorqueReading& ft = r.ft[static_cast<std::size_t>(k)];
    if (wrench) put(wrench, ft.wrench_sensor.m);
    if (zmp_sole) put(zmp_sole, ft.zmp_sole);
    if (zmp_world) put(zmp_world, ft.zmp_world);
    if (normal_force) *normal_force = ft.normal_force;
    if (zmp_valid) *zmp_valid = ft.valid_zmp ? 1 : 0;
    return FULCRUM_OK;
  });
}

int fulcrum_sim_imu(const fulcrum_sim* s, double quat[4], double gyro[3]) {
  return guard<int>("fulcrum_sim_imu", FULCRUM_ERROR, [&]() -> int {
    if (int r = checkSim("fulcrum_sim_imu", s)) return r;
    const fulcrum::SensorReadings& r = worldOf(s).sensors();
    if (quat) {
      quat[0] = r.base_orientation.w();
      quat[1] = r.base_orientation.x();
      quat[2] = r.base_orientation.y();
      quat[3] = r.base_orientation.z();
    }
    if (gyro) put(gyro, r.base_angular_velocity);
    return FULCRUM_OK;
  });
}

int fulcrum_sim_encoders(const fulcrum_sim* s, double* q, double* v) {
  return guard<int>("fulcrum_sim_encoders", FULCRUM_ERROR, [&]() -> int {
    static const char* where = "fulcrum_sim_encoders";
    if (int r = checkSim(where, s)) return r;
    const fulcrum::SensorReadings& r = worldOf(s).sensors();
    const int nj = worldOf(s).model().njoints;
    if (r.q.size() != nj || r.v.size() != nj) return fail(where, "no encoder reading yet (step the sim first)");
    if (q) Eigen::Map<VecX>(q, nj) = r.q;
    if (v) Eigen::Map<VecX>(v, nj) = r.v;
    return FULCRUM_OK;
  });
}

int fulcrum_sim_sole_wrench(const fulcrum_sim* s, int k, double wrench_world[6], double cop_world[3],
                            double* normal_force, int* status, int* points_in_contact) {
  return guard<int>("fulcrum_sim_sole_wrench", FULCRUM_ERROR, [&]() -> int {
    static const char* where = "fulcrum_sim_sole_wrench";
    if (badSole(where, s, k)) return FULCRUM_ERROR;
    const std::vector<fulcrum::sim::SoleWrench>& ws = worldOf(s).soleWrenches();
    if (static_cast<std::size_t>(k) >= ws.size()) return fail(where, "no contact evaluation yet (step the sim first)");
    const fulcrum::sim::SoleWrench& w = ws[static_cast<std::size_t>(k)];
    if (wrench_world) put(wrench_world, w.wrench_world.m);
    if (cop_world) put(cop_world, w.cop_world);
    if (normal_force) *normal_force = w.normal_force;
    if (status) *status = static_cast<int>(w.status);
    if (points_in_contact) *points_in_contact = w.points_in_contact;
    return FULCRUM_OK;
  });
}

int fulcrum_sim_num_geometries(const fulcrum_sim* s) {
  if (checkSim("fulcrum_sim_num_geometries", s)) return -1;
  return static_cast<int>(worldOf(s).contact().geometries().size());
}

const char* fulcrum_sim_geometry_name(const fulcrum_sim* s, int g) {
  return guard<const char*>("fulcrum_sim_geometry_name", nullptr, [&]() -> const char* {
    if (badGeometry("fulcrum_sim_geometry_name", s, g)) return nullptr;
    return worldOf(s).contact().geometries()[static_cast<std::size_t>(g)].spec.name.c_str();
  });
}

int fulcrum_sim_geometry_contact(const fulcrum_sim* s, int g, int* touching_slots, double* depth, double force_world[3]) {
  return guard<int>("fulcrum_sim_geometry_contact", FULCRUM_ERROR, [&]() -> int {
    if (badGeometry("fulcrum_sim_geometry_contact", s, g)) return FULCRUM_ERROR;
    const fulcrum::sim::World::GeometryTouch t = worldOf(s).geometryTouch(g);
    if (touching_slots) *touching_slots = t.slots;
    if (depth) *depth = t.depth;
    if (force_world) put(force_world, t.force);
    return FULCRUM_OK;
  });
}

}  // extern "C"
