// _fulcrum: the extension behind the Python package `fulcrum` (pybind11 + NumPy).
//
// Models, Data and the rigid-body algorithms (aba, rnea, crba, centroidal, and a
// threaded aba over a batch of states), the YAML scenarios as a steppable
// Simulation (with the World's step split for controllers written in Python),
// and runScenario. Every C++ exception becomes fulcrum.Error with a one-line
// message; arrays of the wrong shape are ValueErrors naming the expected shape.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <type_traits>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "fulcrum/engine/engine.h"
#include "fulcrum/engine/inputs.h"
#include "fulcrum/io/log.h"
#include "fulcrum/robots/urdf_loader.h"
#include "fulcrum/scenario/scenario.h"
#include "fulcrum/scenario/sweep.h"
#include "fulcrum/sim/world.h"
#include "fulcrum/version.h"
#include "fulcrum/view/view.h"

namespace py = pybind11;
using fulcrum::Data;
using fulcrum::MatX;
using fulcrum::Model;
using fulcrum::VecX;

namespace {

// ---- errors -------------------------------------------------------------------

// Thrown by the bindings themselves; becomes fulcrum.Error like every other C++ exception.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The CLI's one-line messages.
using fulcrum::io::oneLine;

std::string shapeText(const std::vector<py::ssize_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  if (shape.size() == 1) s += ",";
  return s + ")";
}

std::string numberText(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return fulcrum::formatNumber(x);
}

// ---- array conversion -----------------------------------------------------------

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

Array toArray(const py::handle& obj, const char* name) {
  Array a = Array::ensure(obj);
  if (!a) {
    PyErr_Clear();
    throw py::value_error(std::string(name) + " must be convertible to a float64 array");
  }
  return a;
}

// A 1-D input of n entries, copied into `out`. Shape errors are ValueErrors,
// non-finite entries fulcrum.Errors naming the array and the index.
void readVector(const py::handle& obj, const char* name, const char* size_name, int n, VecX& out) {
  const Array a = toArray(obj, name);
  std::vector<py::ssize_t> shape(a.shape(), a.shape() + a.ndim());
  if (a.ndim() != 1 || a.shape(0) != n)
    throw py::value_error(std::string(name) + " must have shape (" + size_name + ",) = (" + std::to_string(n) + ",), got " +
                          shapeText(shape));
  const std::string e = fulcrum::checkFinite(name, a.data(), n);
  if (!e.empty()) throw Error(e);
  out = Eigen::Map<const VecX>(a.data(), n);
}

// A configuration q of m: shape, then the check every binding shares
// (fulcrum::checkConfiguration: finite, a base quaternion that is not zero).
void readConfiguration(const Model& m, const py::handle& obj, const char* name, VecX& out) {
  const Array a = toArray(obj, name);
  std::vector<py::ssize_t> shape(a.shape(), a.shape() + a.ndim());
  if (a.ndim() != 1 || a.shape(0) != m.nq)
    throw py::value_error(std::string(name) + " must have shape (nq,) = (" + std::to_string(m.nq) + ",), got " + shapeText(shape));
  const std::string e = fulcrum::checkConfiguration(m, name, a.data());
  if (!e.empty()) throw Error(e);
  out = Eigen::Map<const VecX>(a.data(), m.nq);
}

// A 2-D input (rows, cols); rows < 0: any number of rows. With a model, each row
// is a configuration of it (fulcrum::checkConfiguration), else finite entries.
Array readMatrix(const py::handle& obj, const char* name, const char* col_name, long rows, int cols,
                 const Model* configuration_of = nullptr) {
  Array a = toArray(obj, name);
  std::vector<py::ssize_t> shape(a.shape(), a.shape() + a.ndim());
  const std::string want = std::string("(") + (rows < 0 ? std::string("N") : std::to_string(rows)) + ", " + col_name + ") = (" +
                           (rows < 0 ? std::string("N") : std::to_string(rows)) + ", " + std::to_string(cols) + ")";
  if (a.ndim() != 2 || a.shape(1) != cols || (rows >= 0 && a.shape(0) != rows))
    throw py::value_error(std::string(name) + " must have shape " + want + ", got " + shapeText(shape));
  const double* p = a.data();
  const py::ssize_t n = a.shape(0);
  for (py::ssize_t r = 0; r < n; ++r) {
    const std::string e = configuration_of ? fulcrum::checkConfiguration(*configuration_of, name, p + r * cols, r)
                                           : fulcrum::checkFinite(name, p + r * cols, cols, r);
    if (!e.empty()) throw Error(e);
  }
  return a;
}

py::array_t<double> vectorOut(const double* p, std::size_t n) {
  py::array_t<double> out(static_cast<py::ssize_t>(n));
  std::copy(p, p + n, out.mutable_data());
  return out;
}
py::array_t<double> vectorOut(const VecX& v) { return vectorOut(v.data(), static_cast<std::size_t>(v.size())); }
template <int N>
py::array_t<double> vectorOut(const Eigen::Matrix<double, N, 1>& v) { return vectorOut(v.data(), N); }

// ---- Model and Data -------------------------------------------------------------

using ModelPtr = std::shared_ptr<Model>;  // Python sees read-only properties but gravity

struct PyData {
  explicit PyData(ModelPtr m) : model(std::move(m)), data(*model) {}
  ModelPtr model;
  Data data;
};

void checkPair(const ModelPtr& m, const PyData& d, const char* fn) {
  if (d.model.get() != m.get())
    throw Error(std::string(fn) + ": the Data was made for another Model (model '" + d.model->name + "', nv = " +
                std::to_string(d.model->nv) + "); make one with fulcrum.Data(model)");
}

ModelPtr loadUrdf(const std::string& path, bool floating) {
  fulcrum::robots::UrdfResult r;
  try {
    r = fulcrum::robots::loadUrdfFile(path, fulcrum::robots::UrdfOptions{floating});
  } catch (const fulcrum::ModelError& e) {
    std::string msg = oneLine(e.what());
    if (msg.rfind(path, 0) != 0) msg = path + ": " + msg;
    throw Error(msg);
  }
  for (const std::string& w : r.warnings) {
    const std::string msg = oneLine(path + ": " + w);
    if (PyErr_WarnEx(PyExc_UserWarning, msg.c_str(), 1) != 0) throw py::error_already_set();
  }
  return std::make_shared<Model>(std::move(r.model));
}

int jointIndex(const Model& m, const std::string& name) {
  const int j = m.jointIndex(name);
  if (j < 0) {
    std::string names;
    for (const std::string& n : m.joint_names) names += (names.empty() ? "" : ", ") + n;
    throw Error("unknown joint '" + name + "' in model '" + m.name + "' (joints: " + names + ")");
  }
  return j;
}

py::array_t<double> abaBatch(const ModelPtr& mp, const py::object& Qo, const py::object& Vo, const py::object& To, int threads) {
  const Model& m = *mp;
  if (const std::string e = fulcrum::checkThreadCount("threads", threads); !e.empty()) throw py::value_error(e);
  const Array Q = readMatrix(Qo, "Q", "nq", -1, m.nq, &m);
  const long n = static_cast<long>(Q.shape(0));
  const Array V = readMatrix(Vo, "V", "nv", n, m.nv);
  const Array T = readMatrix(To, "TAU", "nv", n, m.nv);
  py::array_t<double> out({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(m.nv)});
  const double* q = Q.data();
  const double* v = V.data();
  const double* tau = T.data();
  double* ddq = out.mutable_data();
  const int nq = m.nq, nv = m.nv;

  long nt = threads > 0 ? threads : static_cast<long>(std::max(1u, std::thread::hardware_concurrency()));
  nt = std::max(1L, std::min(nt, n));
  std::vector<std::string> errors(static_cast<std::size_t>(nt));
  // Rows [k n / nt, (k + 1) n / nt) to thread k, each with its own Data: the
  // result does not depend on the number of threads (each row is one aba call).
  auto work = [&](long k) {
    try {
      Data d(m);
      VecX qi(nq), vi(nv), ti(nv);
      const long r0 = k * n / nt, r1 = (k + 1) * n / nt;
      for (long r = r0; r < r1; ++r) {
        std::copy(q + r * nq, q + (r + 1) * nq, qi.data());
        std::copy(v + r * nv, v + (r + 1) * nv, vi.data());
        std::copy(tau + r * nv, tau + (r + 1) * nv, ti.data());
        const VecX& a = fulcrum::aba(m, d, qi, vi, ti);
        std::copy(a.data(), a.data() + nv, ddq + r * nv);
      }
    } catch (const std::exception& e) {
      errors[static_cast<std::size_t>(k)] = e.what();
    }
  };
  {
    py::gil_scoped_release release;
    if (nt == 1) {
      work(0);
    } else {
      // A thread the system refuses to start (std::system_error) is not an
      // error: its rows run here, after the others (same result either way).
      std::vector<std::thread> pool;
      std::vector<long> here{0};
      try {
        pool.reserve(static_cast<std::size_t>(nt - 1));
      } catch (const std::exception&) {
      }
      for (long k = 1; k < nt; ++k) {
        try {
          pool.emplace_back(work, k);
        } catch (const std::system_error&) {
          here.push_back(k);
        } catch (const std::bad_alloc&) {
          here.push_back(k);
        }
      }
      for (long k : here) work(k);
      for (std::thread& t : pool) t.join();
    }
  }
  for (const std::string& e : errors)
    if (!e.empty()) throw Error("aba_batch: " + e);
  return out;
}

// ---- Simulation -----------------------------------------------------------------

namespace sc = fulcrum::scenario;
namespace sim = fulcrum::sim;
namespace io = fulcrum::io;

// The divergence message of a failed step ("" when the step was good).
std::string stepRunner(sc::Runner& r) {
  if (r.step() == sim::StepStatus::Ok) return {};
  const std::string& e = r.world().lastError();
  return e.empty() ? std::string("the simulation diverged") : e;
}

// The models owned by a Simulation's world (Simulation.model): read-only from
// Python, as fulcrum_model_set_gravity refuses a simulation's model in C (a
// write would change the world under its own feet, outside its lock).
std::mutex& simModelsMutex() {
  static std::mutex m;
  return m;
}
std::set<const Model*>& simModels() {
  static std::set<const Model*> s;
  return s;
}
bool isSimModel(const Model& m) {
  std::lock_guard<std::mutex> g(simModelsMutex());
  return simModels().count(&m) != 0;
}

// One scenario Runner behind a per-simulation mutex: every method that reads or
// writes the world takes it (Simulation::Lock), so two Python threads sharing a
// simulation are serialised; step() releases the GIL while it holds the mutex.
// The GIL is never held while waiting for the mutex (Lock releases it first),
// so a thread stepping (mutex held, GIL released) and a thread waiting for the
// mutex cannot deadlock.
class Simulation {
 public:
  Simulation(const std::string& path, std::optional<double> duration) {
    sc::ScenarioSpec spec = sc::loadScenario(path);
    if (duration) sc::setDuration(spec, *duration);
    // The runner's model stays registered as a simulation's (read-only) until
    // the runner is deleted, which may be after the Simulation (s.model keeps it).
    runner_ = std::shared_ptr<sc::Runner>(new sc::Runner(spec), [](sc::Runner* r) {
      {
        std::lock_guard<std::mutex> g(simModelsMutex());
        simModels().erase(&r->world().model());
      }
      delete r;
    });
    {
      std::lock_guard<std::mutex> g(simModelsMutex());
      simModels().insert(&runner_->world().model());
    }
    // The world's own model, shared with the runner: the same Model for every
    // access (Data(s.model) pairs with s.model), and it keeps the runner alive
    // when it outlives the simulation. Python sees only read-only properties.
    model_ = ModelPtr(runner_, const_cast<Model*>(&runner_->world().model()));
  }

  // The mutex, taken with the GIL released while waiting; held until the end of the scope.
  class Lock {
   public:
    explicit Lock(const Simulation& s) : lock_(s.mutex_, std::try_to_lock) {
      if (!lock_.owns_lock()) {
        py::gil_scoped_release release;
        lock_.lock();
      }
    }

   private:
    std::unique_lock<std::mutex> lock_;
  };

  // Callers hold a Lock.
  sim::World& world() { return runner_->world(); }
  const sc::Runner& runner() const { return *runner_; }
  // The one Python object of the model (made on first access).
  py::object modelObject() {
    if (!model_object_) model_object_ = py::cast(model_);
    return model_object_;
  }

  void step(long n) {
    if (n < 0) throw py::value_error("n must be >= 0, got " + std::to_string(n));
    Lock lock(*this);
    std::string err;
    {
      py::gil_scoped_release release;
      for (long i = 0; i < n && err.empty(); ++i) err = stepRunner(*runner_);
    }
    if (!err.empty()) throw Error(oneLine(err));
  }
  void step1() {
    Lock lock(*this);
    runner_->step1();
  }
  void step2() {
    Lock lock(*this);
    if (runner_->step2() != sim::StepStatus::Ok) {
      const std::string& e = world().lastError();
      throw Error(oneLine(e.empty() ? std::string("the simulation diverged") : e));
    }
  }

  bool externalControl() {
    Lock lock(*this);
    return runner_->externalControl();
  }
  void setExternalControl(bool on) {
    Lock lock(*this);
    runner_->setExternalControl(on);
  }

  // Callers hold a Lock.
  int actuatorIndex(const py::object& which) {
    const auto& acts = world().actuators();
    const int na = static_cast<int>(acts.size());
    if (py::isinstance<py::str>(which)) {
      const std::string name = which.cast<std::string>();
      const int i = world().actuatorIndex(name);
      if (i < 0) {
        std::string names;
        for (const auto& a : acts) names += (names.empty() ? "" : ", ") + a.joint;
        throw Error("no actuator on joint '" + name + "' (actuators: " + (names.empty() ? "none" : names) + ")");
      }
      return i;
    }
    if (!py::isinstance<py::int_>(which)) throw py::type_error("actuator must be an index (int) or a joint name (str)");
    const long i = which.cast<long>();
    if (i < 0 || i >= na)
      throw Error("actuator index " + std::to_string(i) + " out of range (" + std::to_string(na) + " actuators)");
    return static_cast<int>(i);
  }

  void setCommand(const py::object& which, double value, double rate) {
    Lock lock(*this);
    const int i = actuatorIndex(which);
    if (!std::isfinite(value)) throw Error("set_command: value is not finite (" + numberText(value) + ")");
    if (!std::isfinite(rate)) throw Error("set_command: rate is not finite (" + numberText(rate) + ")");
    if (!world().setCommand(i, value, rate)) throw Error("set_command: the world refused the command");
  }

  void setCommands(const py::object& values) {
    const Array a = toArray(values, "commands");  // any Python conversion before the lock
    Lock lock(*this);
    VecX c;
    readVector(a, "commands", "na", static_cast<int>(world().actuators().size()), c);
    for (int i = 0; i < c.size(); ++i) world().commands().value[static_cast<std::size_t>(i)] = c[i];
  }

  py::array_t<double> getState() {
    Lock lock(*this);
    py::array_t<double> out(static_cast<py::ssize_t>(world().stateSize()));
    world().getState(out.mutable_data());
    return out;
  }
  void setState(const py::object& x) {
    const Array a = toArray(x, "state");
    Lock lock(*this);
    const std::size_t n = world().stateSize();
    std::vector<py::ssize_t> shape(a.shape(), a.shape() + a.ndim());
    if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n)
      throw py::value_error("state must have shape (state_size,) = (" + std::to_string(n) + ",), got " + shapeText(shape));
    if (!world().setState(a.data(), n)) throw Error(oneLine("set_state: " + world().lastError()));
  }

 private:
  std::shared_ptr<sc::Runner> runner_;
  ModelPtr model_;
  py::object model_object_;
  mutable std::mutex mutex_;
};

// A property of the simulation read under its lock: locked([](Simulation& s) { ... }).
template <class F>
auto locked(F f) {
  return [f](Simulation& s) {
    Simulation::Lock lock(s);
    return f(s);
  };
}

py::dict forceTorque(const fulcrum::ForceTorqueReading& r) {
  py::dict d;
  d["wrench"] = vectorOut(r.wrench_sensor.m);
  d["zmp_sole"] = vectorOut(r.zmp_sole);
  d["zmp_world"] = vectorOut(r.zmp_world);
  d["normal_force"] = r.normal_force;
  d["valid_zmp"] = r.valid_zmp;
  return d;
}

py::dict sensorsDict(const fulcrum::SensorReadings& s) {
  py::dict d;
  d["t"] = s.t;
  d["q"] = vectorOut(s.q);
  d["v"] = vectorOut(s.v);
  const fulcrum::Quat& o = s.base_orientation;
  const double quat[4] = {o.w(), o.x(), o.y(), o.z()};
  d["imu_quaternion"] = vectorOut(quat, 4);
  d["gyro"] = vectorOut(s.base_angular_velocity);
  py::list ft;
  for (const auto& r : s.ft) ft.append(forceTorque(r));
  d["ft"] = ft;
  return d;
}

// ---- the module's parts ---------------------------------------------------------

void bindModel(py::module_& m) {
  // ---- Model ----
  py::class_<Model, ModelPtr>(m, "Model", "A rigid-body tree (fulcrum::Model); read-only but for gravity.")
      .def_property_readonly("name", [](const Model& x) { return x.name; })
      .def_property_readonly("floating", [](const Model& x) { return x.floating; })
      .def_property_readonly("nq", [](const Model& x) { return x.nq; })
      .def_property_readonly("nv", [](const Model& x) { return x.nv; })
      .def_property_readonly("nbodies", [](const Model& x) { return x.nb; })
      .def_property_readonly("njoints", [](const Model& x) { return x.njoints; })
      .def_property_readonly("joint_names", [](const Model& x) { return x.joint_names; })
      .def_property_readonly("body_names", [](const Model& x) { return x.body_names; })
      .def_property_readonly("frame_names",
                             [](const Model& x) {
                               std::vector<std::string> n;
                               for (const auto& f : x.frames) n.push_back(f.name);
                               return n;
                             })
      .def_property_readonly("mass", [](const Model& x) { return x.totalMass(); })
      .def_property(
          "gravity", [](const Model& x) { return vectorOut(x.gravity); },
          [](Model& x, const Array& g) {
            if (isSimModel(x))
              throw Error("gravity: this model is a Simulation's (s.model) and is read-only; set physics.gravity "
                          "in the scenario, or load the model with fulcrum.load_urdf to change it");
            if (g.ndim() != 1 || g.shape(0) != 3) throw Error("gravity: expected 3 numbers [x, y, z] in m/s^2");
            for (int k = 0; k < 3; ++k)
              if (!std::isfinite(g.data()[k])) throw Error("gravity[" + std::to_string(k) + "] is not finite");
            x.gravity = fulcrum::Vec3(g.data()[0], g.data()[1], g.data()[2]);
          },
          "Gravity [m/s^2], world axes, for the algorithms (a Simulation's is its scenario's physics.gravity).")
      .def("joint_q_index", [](const Model& x, const std::string& n) { return x.jointQ(jointIndex(x, n)); }, py::arg("name"),
           "Index of the joint's position in q.")
      .def("joint_v_index", [](const Model& x, const std::string& n) { return x.jointV(jointIndex(x, n)); }, py::arg("name"),
           "Index of the joint's velocity in v.")
      .def("neutral", [](const Model& x) { return vectorOut(x.neutral()); }, "Neutral configuration (nq,).")
      .def("__repr__", [](const Model& x) {
        return "<fulcrum.Model '" + x.name + "' " + (x.floating ? "floating" : "fixed") + " nq=" + std::to_string(x.nq) +
               " nv=" + std::to_string(x.nv) + ">";
      });

  m.def("load_urdf", &loadUrdf, py::arg("path"), py::arg("floating") = true,
        "Loads a URDF file (floating: a free-flyer at the root link).");
}

void bindAlgorithms(py::module_& m) {
  // ---- Data ----
  py::class_<PyData>(m, "Data", "Per-call buffers of the algorithms for one Model (fulcrum::Data).")
      .def(py::init([](ModelPtr mp) {
             if (!mp) throw py::type_error("Data(model): model must be a fulcrum.Model");
             return std::make_unique<PyData>(std::move(mp));
           }),
           py::arg("model"), py::keep_alive<1, 2>())
      .def_property_readonly("model", [](const PyData& d) { return d.model; });

  m.def(
      "aba",
      [](const ModelPtr& mp, PyData& d, const py::object& q, const py::object& v, const py::object& tau) {
        checkPair(mp, d, "aba");
        VecX qq, vv, tt;
        readConfiguration(*mp, q, "q", qq);
        readVector(v, "v", "nv", mp->nv, vv);
        readVector(tau, "tau", "nv", mp->nv, tt);
        return vectorOut(fulcrum::aba(*mp, d.data, qq, vv, tt));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("tau"),
      "Forward dynamics (articulated-body algorithm): the accelerations (nv,).");
  m.def(
      "rnea",
      [](const ModelPtr& mp, PyData& d, const py::object& q, const py::object& v, const py::object& a) {
        checkPair(mp, d, "rnea");
        VecX qq, vv, aa;
        readConfiguration(*mp, q, "q", qq);
        readVector(v, "v", "nv", mp->nv, vv);
        readVector(a, "a", "nv", mp->nv, aa);
        return vectorOut(fulcrum::rnea(*mp, d.data, qq, vv, aa));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"),
      "Inverse dynamics (recursive Newton-Euler): the generalised forces (nv,).");
  m.def(
      "crba",
      [](const ModelPtr& mp, PyData& d, const py::object& q) {
        checkPair(mp, d, "crba");
        VecX qq;
        readConfiguration(*mp, q, "q", qq);
        return MatX(fulcrum::crba(*mp, d.data, qq));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), "Joint-space inertia matrix M(q) (nv, nv), armature included.");
  m.def(
      "centroidal",
      [](const ModelPtr& mp, PyData& d, const py::object& q, const py::object& v) {
        checkPair(mp, d, "centroidal");
        VecX qq, vv;
        readConfiguration(*mp, q, "q", qq);
        readVector(v, "v", "nv", mp->nv, vv);
        fulcrum::computeCentroidalMomentum(*mp, d.data, qq, vv);
        return py::make_tuple(vectorOut(d.data.com), vectorOut(d.data.vcom), vectorOut(d.data.hg.m));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"),
      "(com (3,), vcom (3,), hg (6,) = [angular momentum about the CoM; linear momentum]), world axes.");
  m.def("aba_batch", &abaBatch, py::arg("model"), py::arg("Q"), py::arg("V"), py::arg("TAU"), py::arg("threads") = 0,
        "aba on every row of Q (N, nq), V (N, nv), TAU (N, nv) -> (N, nv); threads 0: all cores. The GIL is released; "
        "the result is bit-identical to a loop of aba for any number of threads.");
}

void bindSimulation(py::module_& m) {
  // ---- Simulation ----
  py::class_<Simulation>(m, "Simulation", "A YAML scenario (docs/scenarios.md) ready to step.")
      .def(py::init<const std::string&, std::optional<double>>(), py::arg("path"), py::arg("duration") = py::none())
      .def("step", &Simulation::step, py::arg("n") = 1,
           "n physics steps with the scenario's controller (unless external_control) and pushes; the GIL is released.")
      .def("step1", &Simulation::step1, "First half of a step: the scenario's pushes, kinematics, contact, and the sensors when control_due.")
      .def("step2", &Simulation::step2, "Second half: actuators from the held commands, dynamics, integration.")
      .def_property_readonly("control_due", locked([](Simulation& s) { return s.world().controlDue(); }))
      .def_property("external_control", &Simulation::externalControl, &Simulation::setExternalControl,
                    "True: the scenario's controller is detached; the commands are what Python sets.")
      .def_property_readonly("time", locked([](Simulation& s) { return s.world().state().t; }))
      .def_property_readonly("step_count", locked([](Simulation& s) { return s.world().state().step; }))
      .def_property_readonly("planned_steps", locked([](Simulation& s) { return s.runner().plannedSteps(); }))
      .def_property_readonly("dt", locked([](Simulation& s) { return s.world().config().dt; }))
      .def_property_readonly("control_every", locked([](Simulation& s) { return s.world().config().control_every; }))
      .def_property_readonly("name", locked([](Simulation& s) { return s.runner().spec().name; }))
      .def_property_readonly("state_hash", locked([](Simulation& s) { return io::hex64(s.world().stateHash()); }))
      .def_property_readonly("model", &Simulation::modelObject,
                             "The world's model (armatures of the actuators included): one object for the "
                             "simulation's life, so fulcrum.Data(s.model) pairs with s.model.")
      .def_property_readonly("joint_names", locked([](Simulation& s) { return s.world().model().joint_names; }))
      .def_property_readonly("q", locked([](Simulation& s) { return vectorOut(s.world().state().q); }))
      .def_property_readonly("v", locked([](Simulation& s) { return vectorOut(s.world().state().v); }))
      .def_property_readonly("tau", locked([](Simulation& s) { return vectorOut(s.world().jointTorques()); }),
                             "Joint torques applied in the last step (nv,).")
      .def_property_readonly("actuator_names",
                             locked([](Simulation& s) {
                               std::vector<std::string> n;
                               for (const auto& a : s.world().actuators()) n.push_back(a.joint);
                               return n;
                             }))
      .def_property_readonly("actuator_modes",
                             locked([](Simulation& s) {
                               std::vector<std::string> n;
                               for (const auto& a : s.world().actuators()) n.emplace_back(fulcrum::actuatorModeName(a.mode));
                               return n;
                             }))
      .def("set_command", &Simulation::setCommand, py::arg("actuator"), py::arg("value"), py::arg("rate") = 0.0,
           "Sets one actuator's held command (index or joint name): torque, w_d or q_d (rate: qdot_d, position mode).")
      .def_property(
          "commands", locked([](Simulation& s) { return vectorOut(s.world().commands().value.data(), s.world().commands().value.size()); }),
          &Simulation::setCommands, "Held command values (na,).")
      .def_property_readonly("command_rates",
                             locked([](Simulation& s) { return vectorOut(s.world().commands().rate.data(), s.world().commands().rate.size()); }))
      .def_property_readonly("sensors", locked([](Simulation& s) { return sensorsDict(s.world().sensors()); }),
                             "Readings held since the last controller update: t, q, v, imu_quaternion (w,x,y,z), gyro, ft.")
      .def_property_readonly("sole_names",
                             locked([](Simulation& s) {
                               std::vector<std::string> n;
                               for (const auto& so : s.world().contact().soles()) n.push_back(so.spec.name);
                               return n;
                             }))
      .def_property_readonly("sole_wrenches",
                             locked([](Simulation& s) {
                               py::list out;
                               for (const auto& w : s.world().soleWrenches()) {
                                 py::dict d;
                                 d["wrench"] = vectorOut(w.wrench_world.m);
                                 d["force"] = vectorOut(w.force_world);
                                 d["cop"] = vectorOut(w.cop_world);
                                 d["normal_force"] = w.normal_force;
                                 d["status"] = sim::footContactName(w.status);
                                 d["points_in_contact"] = w.points_in_contact;
                                 out.append(d);
                               }
                               return out;
                             }),
                             "Ground-to-foot wrench per sole (world, about the origin), of the last evaluation.")
      .def_property_readonly("contacts",
                             locked([](Simulation& s) {
                               const sim::World& w = s.world();
                               const int first = w.contact().numPoints();
                               py::list out;
                               for (const sim::Geometry& g : w.contact().geometries())
                                 for (int k = 0; k < g.npoints; ++k) {
                                   const sim::GeometryContact& c =
                                       w.geometryContacts()[static_cast<std::size_t>(g.first_point - first + k)];
                                   if (c.status == sim::PointContact::Lifted) continue;
                                   py::dict d;
                                   d["geometry"] = g.spec.name;
                                   d["link"] = g.spec.frame;
                                   d["slot"] = k;
                                   d["point"] = vectorOut(c.point);
                                   d["normal"] = vectorOut(c.normal);
                                   d["force"] = vectorOut(c.force);
                                   d["depth"] = c.depth;
                                   d["status"] = sim::pointContactName(c.status);
                                   out.append(d);
                                 }
                               return out;
                             }),
                             "The collision geometry's contacts with the ground of the last evaluation (robot.collisions: "
                             "true), one dict per touching slot: geometry, link, slot, point, normal, force (ground -> "
                             "body, world), depth [m], status ('touching' or 'sliding').")
      .def_property_readonly("state_size", locked([](Simulation& s) { return s.world().stateSize(); }))
      .def("get_state", &Simulation::getState, "The whole state as one flat array (World::getState).")
      .def("set_state", &Simulation::setState, py::arg("state"), "Restores a get_state() array (validated).");

  m.def(
      "_run_scenario",
      [](const std::string& path, const std::string& out_dir, std::optional<double> duration) {
        sc::ScenarioSpec spec = sc::loadScenario(path);
        if (duration) sc::setDuration(spec, *duration);
        sc::RunOptions opt;
        opt.out_dir = out_dir;
        opt.quiet = true;
        opt.progress = false;
        sc::RunResult res;
        {
          py::gil_scoped_release release;
          res = sc::runScenario(spec, opt);
        }
        return py::make_tuple(res.files, oneLine(res.error));
      },
      py::arg("path"), py::arg("out_dir"), py::arg("duration") = py::none());
}

void bindSweeps(py::module_& m) {
  // Sweeps (docs/sweeps.md): the sweep as the CLI reads it, with every file its
  // rows depend on gathered by content (the bundle), and a batch of its
  // variants run from a bundle on local threads with the GIL released, never
  // opening a file. fulcrum.sweep() and its Dask tasks are built on these two.
  m.def(
      "_sweep_bundle",
      [](const std::string& text, const std::string& source, const std::string& base_dir, bool yes) {
        sc::SweepSpec sp = sc::parseSweepText(text, source, base_dir);
        sc::checkVariantCount(sp, yes);
        // Each file read once; the hash is taken of the bundle's bytes.
        sp.files = std::make_shared<const sc::InputFiles>(sc::sweepInputFiles(sp));
        py::dict d;
        d["count"] = sp.count;
        d["header"] = sc::csvHeader(sp);
        std::vector<std::string> keys;
        for (const auto& p : sp.params) keys.push_back(p.key);
        d["parameters"] = keys;
        d["metrics"] = sp.metrics;
        const std::string inputs = sc::sweepInputsRecord(sp);
        d["inputs"] = inputs;
        py::list files;
        for (const auto& [path, bytes] : sp.files->files) files.append(py::make_tuple(path, py::bytes(bytes)));
        return py::make_tuple(d, py::make_tuple(text, source, base_dir, py::tuple(files), inputs));
      },
      py::arg("text"), py::arg("source"), py::arg("base_dir"), py::arg("yes") = false);
  m.def(
      "_sweep_rows",
      [](const std::string& text, const std::string& source, const std::string& base_dir,
         const std::vector<std::pair<std::string, std::string>>& files, const std::vector<std::size_t>& indices, unsigned jobs,
         const std::string& inputs, const py::object& done) {
        auto in = std::make_shared<sc::InputFiles>();
        for (const auto& [path, bytes] : files) in->put(path, bytes);
        in->sealed = true;  // never the filesystem: the rows are a function of these bytes
        const sc::SweepSpec sp = sc::parseSweepText(text, source, base_dir, false, in);  // checked by _sweep_bundle
        if (!inputs.empty() && sc::sweepInputsRecord(sp) != inputs)
          throw sc::ScenarioError(source + ": the bundle's files do not give its inputs hash (" + oneLine(inputs) + ")");
        for (std::size_t i : indices)
          if (i >= sp.count) throw std::invalid_argument("variant " + std::to_string(i) + " is out of range (the sweep has " +
                                                         std::to_string(sp.count) + ")");
        auto tuple = [](const sc::SweepRow& r) {
          return py::make_tuple(r.index, r.values, r.metrics, r.state_hash, r.error, r.wall_time_s, r.steps, sc::csvLine(r));
        };
        // done(row): called in index order as each row and all before it are in
        // (the Python error it raises stops the sweep and is raised here).
        struct PythonRaised {};
        std::function<void(const sc::SweepRow&)> each;
        if (!done.is_none())
          each = [&](const sc::SweepRow& r) {
            py::gil_scoped_acquire gil;
            try {
              done(tuple(r));
            } catch (py::error_already_set& e) {
              e.restore();
              throw PythonRaised{};
            }
          };
        std::vector<sc::SweepRow> rows;
        try {
          py::gil_scoped_release release;
          rows = sc::runVariants(sp, indices, jobs, each);
        } catch (const PythonRaised&) {
          throw py::error_already_set();
        }
        py::list out;
        for (const sc::SweepRow& r : rows) out.append(tuple(r));
        return out;
      },
      py::arg("text"), py::arg("source"), py::arg("base_dir"), py::arg("files"), py::arg("indices"), py::arg("jobs") = 0,
      py::arg("inputs") = "", py::arg("done") = py::none());
}

void bindView(py::module_& m) {
  // fulcrum.view (docs/viewer.md): the page of a run, as `fulcrum view` writes it.
  m.def(
      "_view",
      [](const std::string& run, const std::string& out, double fps, const std::string& signals, const std::string& viewer_dir,
         bool replay) {
        fulcrum::view::ViewOptions o;
        o.replay = replay;
        o.run = run;
        o.out = out;
        o.fps = fps;
        o.signals = signals;
        o.viewer_dir = viewer_dir;
        fulcrum::view::ViewResult r;
        try {
          py::gil_scoped_release release;
          r = fulcrum::view::writeView(o);
        } catch (const fulcrum::view::ViewError& e) {
          if (e.kind() == fulcrum::view::ViewError::Kind::Usage) throw py::value_error(e.what());
          throw;
        }
        return py::make_tuple(r.path, r.bytes, r.frames, r.warnings);
      },
      py::arg("run"), py::arg("out"), py::arg("fps"), py::arg("signals"), py::arg("viewer_dir"), py::arg("replay"));
}

}  // namespace

PYBIND11_MODULE(_fulcrum, m) {
  m.doc() = "Fulcrum whole-body dynamics (C++ extension; use the package `fulcrum`)";
  m.attr("__version__") = fulcrum::kVersion;

  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  error.doc() = "Any failure of the engine, with the one-line message the fulcrum CLI prints.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::builtin_exception&) {
      throw;  // ValueError, TypeError, ...: pybind11 translates those
    } catch (const py::error_already_set&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      PyErr_SetString(error.ptr(), oneLine(e.what()).c_str());
    }
  });

  bindModel(m);
  bindAlgorithms(m);
  bindSimulation(m);
  bindSweeps(m);
  bindView(m);
}
