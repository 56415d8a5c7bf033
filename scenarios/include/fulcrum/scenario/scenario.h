// YAML scenarios (docs/scenarios.md): a declarative description of one
// experiment — robot, physics, sensors, ground, soles, actuators with scripted
// commands, initial state, the balance controller, motion keyframes, pushes
// (scripted external wrenches), outputs and metrics — and the one runner that
// steps it (`fulcrum run`, `fulcrum replay`, the C API and the bindings).
//
// The loader turns a file into a ScenarioSpec; every unknown key and bad value
// is a ScenarioError whose message names the file and the key path, e.g.
//   kick.yaml: controller.balance.kind: expected '1dof' or '2dof', got '3dof' (line 12)
//
// Runner loads the URDF once (the bytes it hashes are the bytes it parses),
// builds the world and the ScenarioController, and steps. Runner::run() is the
// one step loop; the log, signals.csv, sticks.csv and the metrics hang off it
// as RunObservers. No JSON or YAML library type crosses this header: the log
// header and the summary are JSON text.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fulcrum/control/balance_controller.h"
#include "fulcrum/control/trajectory.h"
#include "fulcrum/engine/data.h"
#include "fulcrum/engine/model.h"
#include "fulcrum/io/log.h"
#include "fulcrum/sim/ground.h"
#include "fulcrum/sim/world.h"

namespace fulcrum::scenario {

// A bad scenario file or content; what() is one line that starts with the file.
// One line: control characters are escaped (fulcrum::escapeControlCharacters).
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(const std::string& what) : std::runtime_error(escapeControlCharacters(what)) {}
};

// ---- the one rule set (docs/scenarios.md, "Rules for every value") ----------

inline constexpr double kMaxDt = 0.01;             // largest physics step [s]
inline constexpr double kMinDt = 1e-6;             // smallest physics step [s] (1 us: 1e9 steps are 1000 s)
inline constexpr double kMaxMagnitude = 1e9;       // any number beyond this is a mistake
inline constexpr long kMaxSteps = 1000000000L;     // any time or duration, in physics steps
// The number of physics steps that covers `seconds`: ceil(seconds / dt), where
// a quotient within 1e-9 (relative) of a whole number counts as that number.
// A time t maps to the first step at or after it; a run of duration D has
// stepsFor(D, dt) steps (at least D). Returns -1 beyond kMaxSteps.
long stepsFor(double seconds, double dt);

// ---- the spec -----------------------------------------------------------------

struct GroundSpec {
  enum class Kind { Static, Tilting, Scripted } kind = Kind::Static;
  Transform pose;                    // static: the ground frame; tilting: its rest pose
  Vec3 axis = Vec3::UnitY(), pivot = Vec3::Zero();
  double amplitude_deg = 15.0, frequency_hz = 1.0, phase_deg = 0.0;
  std::vector<sim::ScriptedGround::Key> keys;  // scripted (rpy in radians)
};

// An actuator as written: sim::ActuatorSpec plus its constant command.
struct ActuatorEntry {
  sim::ActuatorSpec spec;
  bool has_command = false;          // `command` given (else: position mode holds q0, others 0)
  double command = 0.0, rate = 0.0;
};

// A scripted command change: from time t on (the first controller update at
// or after stepsFor(t, dt)) the joint's actuator gets value / rate.
struct CommandSpec {
  double t = 0.0;
  std::string joint;
  double value = 0.0, rate = 0.0;
};

struct BaseSpec {
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();
  Vec3 linear_velocity = Vec3::Zero(), angular_velocity = Vec3::Zero();  // world axes
};

struct BalanceSpec {
  std::vector<control::SupportFoot> support;
  bool balance = true;
  bool pitch = true, roll = true;
  bool use_poles = true;           // gains from poles {a, b} (mass, CoG height from the model)
  double pole_a = 4.0, pole_b = 8.0;
  control::BalanceGains gains;     // explicit gains (use_poles false)
  control::TorqueController kind = control::TorqueController::TwoDof;
  std::string C = "0.3", CA = "0.083", CB = "pi:0.25,8.33";
  double omega_limit = 0.0;
  std::vector<control::TorqueOffset> offsets;
};

struct MotionSpec {
  control::Interpolation interpolation = control::Interpolation::MinimumJerk;
  std::vector<control::Keyframe> keyframes;
};

// A force (and torque) on a link during [t, t + duration) (whole steps by
// stepsFor, at least one). The point of application is either a world point
// (`point`) or a point fixed in the link (`offset`, link frame; default: the
// link origin).
struct PushSpec {
  double t = 0.0, duration = 0.1;
  std::string link;
  Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
  bool world_point = false;
  Vec3 point = Vec3::Zero();       // world point (world_point)
  Vec3 offset = Vec3::Zero();      // point in the link frame (!world_point)
};

enum class MetricsKind { Auto, Pendulum, Humanoid };

struct FellSpec {
  double com_height_fraction = 0.5;  // fell when the CoG height over the support drops below this x its initial value
  double max_airborne_s = 0.2;       // fell when every support sole is off the ground this long
};

struct OutputSpec {
  // Signal groups in signals.csv: torque, zmp, foot_angle, momentum, com, base, joints.
  std::vector<std::string> signals{"torque", "zmp", "foot_angle", "momentum", "com", "base", "joints"};
  double sticks_every = 0.1;         // [s] between stick-figure samples; 0: no sticks.csv
  bool figures = false;              // `fulcrum run` draws the figures (also --figures)
  std::string view = "side";         // stick pictures: side (x-z) or front (y-z)
};

// Input files held in memory (docs/sweeps.md, "The inputs bundle"): each file
// as (its path as the loader resolves it, its bytes), kept sorted by path. A
// loader that reads an input (a sweep's base scenario, a scenario's URDF)
// looks here first; a sealed set never falls back to the filesystem, so a
// process given one (a Dask worker) never opens a path of the process that
// made it. Any later loader of other inputs (included files, terrain tables)
// reads them through readInputFile too.
struct InputFiles {
  std::vector<std::pair<std::string, std::string>> files;  // (path, bytes), sorted by path, each path once
  bool sealed = false;
  // The bytes of `path`, or null.
  const std::string* find(const std::string& path) const;
  // Adds (or replaces) a file, keeping the order.
  void put(const std::string& path, std::string bytes);
};

// Reads the input file `path`: from `files` (may be null) if it holds it,
// else from the filesystem unless `files` is sealed. On failure returns false
// and sets `error` to "cannot open WHAT: no such file", "cannot read WHAT:
// not a regular file", "cannot read WHAT: <errno text>", or, sealed, "cannot
// open WHAT: not among the in-memory input files".
bool readInputFile(const InputFiles* files, const std::string& path, const std::string& what, std::string& bytes,
                   std::string& error);

// contact.geometry's defaults (docs/contact.md, "Collision geometry").
sim::ContactParams defaultGeometryParams();

struct ScenarioSpec {
  std::string path;                  // the file (absolute; "" when parsed from text)
  std::string source;                // name used in messages (the file name)
  std::string text;                  // the YAML text as read
  std::string base_dir;              // folder relative paths start from
  std::string name;                  // scenario name (default: the file's stem)
  std::string description;
  // robot
  std::string model_path;            // the URDF, resolved against base_dir
  std::shared_ptr<const InputFiles> files;  // in-memory inputs, looked up first (null: the filesystem only)
  bool floating = true;
  // robot.collisions: the URDF's <collision> geometry touches the ground
  // (docs/contact.md, "Collision geometry"), with contact.geometry's parameters
  // (per slot), per link where contact.geometry.links names it.
  bool collisions = false;
  sim::ContactParams geometry_params = defaultGeometryParams();
  std::vector<std::pair<std::string, sim::ContactParams>> geometry_link_params;  // sorted by link name
  // How the URDF's inertias are treated (docs/conventions.md, "Inertia
  // policy"); set by the CLI's --strict-inertia etc., recorded in the log header.
  InertiaPolicy inertia_policy;
  // physics + sensors
  sim::WorldConfig config;
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  // physics.gravity [m/s^2], world axes (the model's)
  double duration = 5.0;             // [s]
  long steps = 0;                    // planned physics steps: stepsFor(duration, dt)
  GroundSpec ground;
  std::vector<sim::SoleSpec> soles;
  std::vector<std::string> sensor_frames;  // per sole ("" = the sole's frame)
  // actuators.default (for joints not listed), if given, and actuators.joints
  std::optional<ActuatorEntry> default_actuator;
  std::vector<ActuatorEntry> listed_actuators;
  std::vector<CommandSpec> commands;  // file order
  // initial state
  std::vector<std::pair<std::string, double>> q0, v0;  // by joint name [rad], [rad/s]
  std::optional<BaseSpec> base;
  bool settle = false;
  std::optional<BalanceSpec> balance;
  std::optional<MotionSpec> motion;
  std::vector<PushSpec> pushes;
  OutputSpec outputs;
  MetricsKind metrics = MetricsKind::Auto;
  FellSpec fell;
  double max_lean_deg = 0.0;         // metrics stop once the CoG leans more than this [deg]; 0: never
};

// Parses YAML text. `source` names it in errors, `base_dir` is where relative
// paths start. Throws ScenarioError.
ScenarioSpec parseScenarioText(const std::string& text, const std::string& source, const std::string& base_dir);
// Reads and parses a file. Throws ScenarioError.
ScenarioSpec loadScenario(const std::string& path);
// Sets the duration (and the planned steps). Throws ScenarioError when not in
// (0, kMaxSteps x dt].
void setDuration(ScenarioSpec& spec, double seconds);
// FNV-1a of the YAML text (what checkpoints are tied to).
std::uint64_t scenarioHash(const ScenarioSpec& spec);

// The actuator commands before motion and balance: per actuator its constant
// command (or the hold / 0 default), and the scripted changes by step.
struct CommandScript {
  struct Change {
    long step = 0;
    std::size_t actuator = 0;
    double value = 0.0, rate = 0.0;
  };
  double dt = 0.0;
  std::vector<double> value, rate;   // per actuator, at t = 0
  std::vector<Change> changes;       // sorted by step (stable)
};

// Script + motion + balance as one sim::Controller: every actuator gets its
// scripted command (position mode without one holds its initial angle, others
// 0), the keyframes overwrite the tracked joints (control::TrajectoryCommander),
// then the balance controller overwrites its ankles' commands. update() does
// not allocate. The controller's state is the balance controller's.
class ScenarioController : public sim::Controller {
 public:
  ScenarioController(const sim::World& world, CommandScript script,
                     const std::optional<control::BalanceControllerConfig>& balance,
                     const std::optional<MotionSpec>& motion, const VecX& q0);
  void update(const sim::SensorReadings& sensors, sim::Commands& commands) override;
  std::size_t stateSize() const override;
  void saveState(double* out) const override;
  void restoreState(const double* in) override;
  const control::BalanceController* balance() const { return balance_.get(); }

 private:
  CommandScript script_;
  std::unique_ptr<control::JointTrajectory> trajectory_;
  std::unique_ptr<control::TrajectoryCommander> commander_;
  std::unique_ptr<control::BalanceController> balance_;
};

class Runner;

// Hooks on Runner::run(): onStart before the first step (the state may be a
// restored checkpoint), beforeStep with the state about to be stepped,
// onStep after each good step, onFinish with "" or the divergence message.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void onStart(const Runner&) {}
  virtual void beforeStep(const Runner&) {}
  virtual void onStep(const Runner&) {}
  virtual void onFinish(const Runner&, const std::string& /*error*/) {}
};

// A sole's pose in the world (its frame's placement times the sole's) from
// frame placements already in `d`, and its corner c (0..3 around the rectangle:
// (-,-), (+,-), (+,+), (-,+) in the sole's x, y).
Transform solePose(const Model& m, const Data& d, const sim::SoleSpec& s);
Vec3 soleCorner(const Transform& X_sole, const sim::SoleSpec& s, int c);

// A scenario ready to step.
class Runner {
 public:
  explicit Runner(const ScenarioSpec& spec);  // throws ScenarioError
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  const ScenarioSpec& spec() const { return spec_; }
  sim::World& world() { return *world_; }
  const sim::World& world() const { return *world_; }
  const ScenarioController& controller() const { return *controller_; }
  long plannedSteps() const { return spec_.steps; }
  long stepCount() const { return world_->state().step; }
  const VecX& initialQ() const { return q0_; }
  const VecX& initialV() const { return v0_; }
  const control::BalanceGains* gains() const { return balance_cfg_ ? &balance_cfg_->gains : nullptr; }
  MetricsKind metricsKind() const { return kind_; }
  const std::vector<int>& supportSoles() const { return support_; }  // sole indices
  std::shared_ptr<const sim::Ground> ground() const { return ground_; }

  const std::string& urdfBytes() const { return urdf_; }
  // What the URDF loader warned about under the scenario's inertia policy.
  const std::vector<std::string>& modelWarnings() const { return model_warnings_; }
  std::uint64_t modelHash() const { return model_hash_; }  // io::modelFileHash(URDF bytes, model)
  // Bodies the pushes act on (one external wrench each per step) and their links.
  const std::vector<int>& externalBodies() const { return ext_bodies_; }
  const std::vector<std::string>& externalNames() const { return ext_names_; }

  // Back to the initial state (step 0), the scenario controller's included;
  // drops the pending pushes and an open step1.
  void reset();
  // One physics step with the scenario's pushes; lastExternal() has them.
  // Diverged: the message is in lastError(). Never throws, never allocates.
  [[nodiscard]] sim::StepStatus step();
  // One physics step with given external wrenches, one per external body
  // (replay). Throws std::invalid_argument on a wrong count (a caller's bug).
  [[nodiscard]] sim::StepStatus step(const std::vector<Force>& ext);
  // The step split with the scenario's pushes (World::step1/step2, docs/
  // simulation.md): step1() applies the pushes of the step about to be taken
  // and runs World::step1(); an external controller then reads
  // world().sensors() and writes world().commands(); step2() finishes the
  // step. step1() twice is one step1(); step2() alone runs step1() first;
  // step() == step1(), the scenario controller when due, step2(). Never throw.
  void step1();
  [[nodiscard]] sim::StepStatus step2();
  // Detach (true) or re-attach (false) the scenario's own controller, so that
  // an external one drives the actuators through the step split.
  void setExternalControl(bool external);
  bool externalControl() const { return external_control_; }
  const std::vector<Force>& lastExternal() const { return ext_; }
  const std::string& lastError() const { return world_->lastError(); }

  // The one step loop: steps to plannedSteps() (or the first divergence),
  // calling the observers around each step: onStart, stepObserved() per step,
  // onFinish.
  sim::StepStatus run(const std::vector<RunObserver*>& observers = {});
  // One step of run(): the observers' beforeStep, step(), and their onStep
  // when the step is good. For a caller that drives the loop itself (it calls
  // onStart and onFinish; bench/bench_layers.cpp).
  [[nodiscard]] sim::StepStatus stepObserved(const std::vector<RunObserver*>& observers);
  // World::stateHash() of the current state. Inside stepObserved's onStep
  // calls it is computed once and shared (the metrics' run hash and the log
  // record both need it); elsewhere it is computed on each call.
  std::uint64_t stateHash() const;

  // Checkpoints of this run, and restoring one (checked: same model hash,
  // same scenario hash, step within the plan, state hash after restore).
  // restore() throws ScenarioError starting with `source`.
  io::Checkpoint checkpoint() const;
  void restore(const io::Checkpoint& ck, const std::string& source);

  // The log header for this run, as JSON text (docs/logs.md): the YAML text
  // and what replay needs. `start_checkpoint`: the checkpoint bytes the run
  // resumed from ("" for none).
  std::string logHeader(const std::string& start_checkpoint = "") const;

 private:
  ScenarioSpec spec_;
  std::string urdf_;
  std::vector<std::string> model_warnings_;
  std::uint64_t model_hash_ = 0;
  std::uint64_t step_hash_ = 0;
  bool step_hash_valid_ = false;  // true only while stepObserved runs the onStep observers
  std::shared_ptr<const sim::Ground> ground_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<ScenarioController> controller_;
  std::optional<control::BalanceControllerConfig> balance_cfg_;
  VecX q0_, v0_;
  MetricsKind kind_ = MetricsKind::Pendulum;
  std::vector<int> support_;
  std::vector<int> ext_bodies_;
  std::vector<std::string> ext_names_;
  bool external_control_ = false;
  sim::SimState initial_;            // the state after construction (reset() restores it)
  void applyPushes();
  void planPushes(const Model& model);  // the constructor's step: push_, ext_bodies_, ext_names_, ext_
  struct Push {
    long first = 0, end = 1;
    int slot = 0, body = 0, frame = -1;
  };
  std::vector<Push> push_;
  std::vector<Force> ext_;
  Data data_;  // push points on links
};

// Rebuilds the runner of a run from its log header (JSON text, for `fulcrum
// replay`). `source` names the log in errors. A log of a JSON scenario (log
// format 1, engine 0.1) or of an unknown format is refused with a one-line
// ScenarioError naming its format version. scenario/replay.h replays the log on it.
std::unique_ptr<Runner> makeReplayRunner(const std::string& header_json, const std::string& source);

// Writes the run's log (docs/logs.md) as an observer.
class LogObserver : public RunObserver {
 public:
  // start_checkpoint: the bytes of the checkpoint the run resumed from ("" for none).
  explicit LogObserver(std::string path, std::string start_checkpoint = "");
  ~LogObserver() override;
  void onStart(const Runner& r) override;   // throws io::LogError
  void onStep(const Runner& r) override;
  void onFinish(const Runner& r, const std::string& error) override;
  const std::string& path() const { return path_; }
  long records() const;
  std::uint64_t bytesWritten() const;
  std::uint64_t runHash() const;

 private:
  std::string path_, start_;
  io::LogLayout layout_;
  std::vector<unsigned char> rec_;
  std::unique_ptr<io::LogWriter> writer_;
};

// ---- running with outputs ---------------------------------------------------

struct RunOptions {
  std::string out_dir;               // required
  bool quiet = false;
  bool progress = false;             // draw a progress bar on stderr
  bool write_log = true;
  long checkpoint_at = -1;           // write a checkpoint after this step (-1: none)
  std::string checkpoint_path;       // ... to this file
  std::string resume_path;           // start from this checkpoint ("" : the initial state)
};

struct RunResult {
  std::string summary;               // summary.json's text
  std::vector<std::string> files;    // written, in order
  std::string error;                 // the divergence message, if the run diverged
  // From the summary, for convenience.
  bool fell = false;
  std::string fell_reason;           // "" when it did not fall
  double fell_time_s = 0.0;
  long first_step = 1, last_step = 0;  // the steps run (first_step > last_step: none)
  double duration_s = 0.0, wall_time_s = 0.0;
  std::string state_hash, run_hash;  // "0x..." (io::hex64)
  long log_records = 0;
  std::uint64_t log_bytes = 0;
  bool checkpoint_written = false;
  std::vector<std::string> model_warnings;  // the URDF loader's (Runner::modelWarnings)
  // The metrics of the scenario's kind: (name, JSON value text), summary order.
  std::vector<std::pair<std::string, std::string>> headline;
};

// The observers runScenario hangs on a run, in its order: the tick
// kinematics, sticks.csv and signals.csv (streamed to csv_dir, when not
// empty, as "<file>.tmp" and renamed into place by onFinish), the metrics (and
// the run hash) and, when log_path is not empty, the log. For a caller that
// steps a scenario exactly as `fulcrum run` does, outputs included: onStart on
// observers(), Runner::stepObserved(observers()) per step, onFinish. Memory
// does not grow with the run's length, and no step allocates after the first
// ticks (tests/no_alloc_test.cpp).
class RunOutputs {
 public:
  // csv_dir "": no signals.csv or sticks.csv (a sweep's variant).
  RunOutputs(const Runner& r, const std::string& log_path, const std::string& start_checkpoint = "",
             const std::string& csv_dir = "");
  ~RunOutputs();
  RunOutputs(const RunOutputs&) = delete;
  RunOutputs& operator=(const RunOutputs&) = delete;
  const std::vector<RunObserver*>& observers() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  friend struct RunOutputsAccess;  // runScenario's and runScenarioMetrics' (outputs.cpp)
};

// The run hash summary.json reports for the run a log records: the log's own
// run hash (the chain of its records' state hashes) for a run from its start;
// for a resumed run, whose log holds only the tail, the same chain continued
// from the run hash its start checkpoint carries. Throws io::LogError when the
// header's start checkpoint does not decode.
std::uint64_t wholeRunHash(const io::LogReader& log);

// The keys of summary.json (docs/scenarios.md) in their order, the headline
// metrics of a kind (repeated at the top level after "view"), and the keys of
// its "metrics" object.
const std::vector<std::string>& summaryKeys();
const std::vector<std::string>& headlineKeys(MetricsKind kind);
const std::vector<std::string>& metricKeys();
// The nested keys as paths: gains.k_px, ..., model.mass_kg, model.initial_com_height_m.
const std::vector<std::string>& summaryNestedKeys();

// Runs the scenario and writes DIR/run.flog, signals.csv, sticks.csv and
// summary.json (each atomically), and the checkpoint if asked. Throws
// ScenarioError / io::LogError.
RunResult runScenario(const ScenarioSpec& spec, const RunOptions& opt);
// The same run without the output folder: no signals.csv, sticks.csv or
// summary.json (RunResult::summary has the summary's text, wall time
// included), and the log only when log_path is not empty. The metrics and
// hashes are those of runScenario (a sweep's variant, scenario/sweep.h).
RunResult runScenarioMetrics(const ScenarioSpec& spec, const std::string& log_path = "");

}  // namespace fulcrum::scenario
