// A deterministic fixed-step world: sensors -> controller -> actuators ->
// contact forces -> ABA with the external wrenches -> integration.
//
// The controller and the sensors run every `control_every` physics steps with
// zero-order hold of the commands; actuator torques are recomputed every physics
// step (a servo amplifier's loop is faster than the controller). Nothing in
// step() touches the heap. Same inputs and binary => the same bits.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fulcrum/engine/data.h"
#include "fulcrum/engine/model.h"
#include "fulcrum/engine/robot_io.h"
#include "fulcrum/sim/contact.h"
#include "fulcrum/sim/ground.h"

namespace fulcrum::sim {

// What World::step reports (no exception on the hot path).
enum class StepStatus : int {
  Ok = 0,
  Diverged = 1,        // the state stopped being finite or exceeded the guard, or the dynamics
                       // failed (a singular mass matrix); lastError() says where and why
};

// Thrown by World::stepOrThrow (and by tools that prefer exceptions) when the
// state stops being finite or explodes; what() names the step, the time and
// the quantity.
class SimulationError : public std::runtime_error {
 public:
  SimulationError(const std::string& what, long step, double t) : std::runtime_error(what), step(step), time(t) {}
  long step;
  double time;
};

// The controller boundary lives in fulcrum::engine (robot_io.h), so that
// controllers do not depend on the simulator; these names keep working here.
using fulcrum::ActuatorMode;
using fulcrum::actuatorModeName;
using fulcrum::Commands;
using fulcrum::Controller;
using fulcrum::ForceTorqueReading;
using fulcrum::SensorReadings;

// A geared servo. Velocity mode realises q = P w_d with P = 1/(s (T s + 1)):
// tau = (J / T) (w_d - qdot), limited to +-effort, acting through the joint's
// armature (so the joint stays backdrivable: a load torque moves it). Position
// mode feeds w_d = qdot_d + k_pos (q_d - q) to the same velocity loop, i.e. a PD
// with Kd = J / T and Kp = k_pos Kd. Torque mode applies the command, limited.
// A geared servo's rotor, seen through the gear, adds `armature` to the joint's
// inertia; it also keeps the explicit velocity loop stable on light links
// (dt K / (armature + link inertia) well below 2).
struct ActuatorSpec {
  std::string joint;
  ActuatorMode mode = ActuatorMode::Velocity;
  double time_constant = 0.004;   // T [s] of P (the paper's 0.004 s)
  double inertia = 0.0;           // J [kg m^2]; 0: armature + M_jj at the neutral pose
  double armature = 0.0;          // reflected rotor inertia [kg m^2] (rotor inertia x gear ratio^2),
                                  // added to the joint's armature in the world's model
  double position_gain = 50.0;    // k_pos [1/s] for position mode
  double effort_limit = 0.0;      // [N m]; 0: the model's effort limit (inf if none)
};

enum class Integrator : unsigned char { SemiImplicitEuler = 0, RK4 = 1 };
const char* integratorName(Integrator i);

// Optional sensor noise: zero-mean Gaussian with these standard deviations,
// drawn from a seeded SplitMix64 generator whose state is part of SimState (so
// runs, replays and checkpoints reproduce it). All zero by default.
struct SensorNoise {
  double encoder_position = 0.0;  // [rad or m]
  double encoder_velocity = 0.0;  // [rad/s or m/s]
  double gyro = 0.0;              // [rad/s], per axis
  double force = 0.0;             // [N], per axis of the F/T sensors
  double torque = 0.0;            // [N m], per axis of the F/T sensors
  std::uint64_t seed = 0;
  bool any() const { return encoder_position > 0 || encoder_velocity > 0 || gyro > 0 || force > 0 || torque > 0; }
};

struct WorldConfig {
  double dt = 2.5e-4;             // physics step [s]
  int control_every = 4;          // controller period in physics steps (1 kHz at dt = 0.25 ms)
  Integrator integrator = Integrator::SemiImplicitEuler;
  double max_velocity = 1.0e3;    // divergence guard [rad/s or m/s]
  double max_position = 1.0e4;    // divergence guard on |q| entries [m or rad]
  double zmp_min_force = 1.0;     // [N] below which the ZMP is not reported
  // Semi-implicit Euler: the servos' damping K acts on the new velocity,
  // (M + dt K) qdd = tau(v) - bias, so stiff servos on light links stay stable
  // far beyond the explicit limit (tested to 21.6x it; docs/simulation.md), and
  // the applied torque still respects the effort limit. RK4 always treats it
  // explicitly.
  bool implicit_servo_damping = true;
  SensorNoise noise;
};

// Everything that evolves: a checkpoint is a copy of this.
struct SimState {
  long step = 0;
  double t = 0.0;
  VecX q, v;
  std::vector<ContactPointState> contact;
  Commands commands;
  std::vector<double> controller;
  std::uint64_t rng = 0;          // sensor-noise generator state (SplitMix64)
  SensorReadings sensors;         // readings held since the last controller update
};

class World {
 public:
  struct SoleSensor {
    std::string frame;            // sensor frame (model frame); default: the sole's frame
  };

  // Throws ModelError (bad sole/actuator spec naming the item) or std::invalid_argument.
  // `geometries`: collision geometry on the bodies (contact.h), touching the
  // ground beside the soles; their slots follow the soles' points in
  // SimState::contact.
  World(Model model, std::shared_ptr<const Ground> ground, std::vector<SoleSpec> soles,
        std::vector<ActuatorSpec> actuators, WorldConfig config,
        std::vector<std::string> sensor_frames = {}, std::vector<GeometrySpec> geometries = {});

  const Model& model() const { return model_; }
  const WorldConfig& config() const { return config_; }
  const ContactModel& contact() const { return contact_; }
  const std::vector<ActuatorSpec>& actuators() const { return actuators_; }
  // Model frame of sole s's force/torque sensor.
  int sensorFrame(int sole) const { return sensor_frame_[sole]; }
  // Index of the actuator on a joint, -1 if none.
  int actuatorIndex(const std::string& joint) const;

  // The world's actuators and soles as the neutral controller interface.
  RobotInterface robotInterface() const;

  // A controller called by step() at the control rate (nullptr: none; the
  // commands then stay what the embedder set, see step1/step2).
  // Its state (Controller::stateSize/saveState) is part of the flat state,
  // the hash and checkpoints.
  void setController(Controller* c);

  // Sets q, v (validated: sizes, finite, unit quaternion) and t = 0, step = 0;
  // drops pending external wrenches and an open step1 (as restore and setState:
  // afterwards the future depends only on the state and the inputs given from
  // then on). A registered controller keeps its own state (restore() a saved
  // SimState to put it back too). Throws std::invalid_argument naming the entry.
  void reset(const VecX& q, const VecX& v);

  // One physics step: step1(), the controller's update when one is due, step2().
  // On divergence returns StepStatus::Diverged with the message in lastError()
  // and the whole state left at the last good step: getState() and stateHash()
  // are what they were before the step (step1's contact anchors and statuses,
  // held sensors and noise draws, the controller's update and commands are
  // undone; with step1/step2, so are the commands written between them). The
  // external wrenches stay pending. Never throws, never allocates (but for the
  // message of a divergence).
  [[nodiscard]] StepStatus step();
  // step(), throwing SimulationError on divergence.
  void stepOrThrow();

  // The step split for external controllers (as MuJoCo's mj_step1/mj_step2):
  // step1() computes the kinematics and contact forces of the current state and,
  // when a controller update is due (controlDue()), reads the sensors into
  // sensors(); the embedder then reads sensors() and writes commands() (or
  // setCommand); step2() applies the actuators, runs the dynamics and
  // integrates. step() == step1(); [controller update if due]; step2(). A
  // registered controller is not called by step1/step2. step1() twice is one
  // step1(); step2() without step1() runs it first.
  void step1();
  [[nodiscard]] StepStatus step2();
  // True when the step about to be taken starts with a controller update (the
  // sensors are read in step1 and the commands are taken in step2).
  bool controlDue() const { return state_.step % config_.control_every == 0; }
  // True between step1() and step2() (reset, restore and setState clear it).
  bool step1Pending() const { return step1_done_; }
  const std::string& lastError() const { return error_; }

  // The held commands (one per actuator, actuators() order). An embedder's
  // controller writes them between step1() and step2() (at any time: they are
  // held until changed).
  Commands& commands() { return state_.commands; }
  const Commands& commands() const { return state_.commands; }
  // Sets one actuator's command; false (nothing changed) on a bad index or a
  // non-finite value.
  bool setCommand(int actuator, double value, double rate = 0.0);

  const SimState& state() const { return state_; }
  const SensorReadings& sensors() const { return state_.sensors; }
  const std::vector<SoleWrench>& soleWrenches() const { return wrenches_; }
  // Per geometry slot (contact().geometries()' slots in order), its contact in
  // the last evaluation.
  const std::vector<GeometryContact>& geometryContacts() const { return geom_contacts_; }
  // Geometry g's contact in the last evaluation: its touching slots, deepest
  // penetration and the ground's total force on it (world).
  struct GeometryTouch {
    int slots = 0;
    double depth = 0.0;
    Vec3 force = Vec3::Zero();
  };
  GeometryTouch geometryTouch(int g) const;
  const VecX& jointTorques() const { return tau_; }   // last applied [nv]
  const Data& data() const { return data_; }          // kinematics of the last evaluation

  // Checkpoint / restore: restore(save()) then step() is bit-identical.
  // restore() validates like reset() (sizes, finite values, unit quaternion,
  // contact statuses) and throws std::invalid_argument naming the entry.
  SimState save() const;
  void restore(const SimState& s);

  // The whole simulation state as one flat array of doubles (as MuJoCo's
  // mjSTATE_INTEGRATION), for tools that save, restore and branch worlds in
  // memory. Layout (docs/simulation.md, "Flat state"):
  //   step, t, q[nq], v[nv], per contact point (anchor x, y, z, status),
  //   commands value[na], rate[na], noise generator (high, low 32 bits),
  //   held sensors (t, q[nj], v[nj], IMU quaternion w x y z, gyro[3],
  //   per sole: wrench[6], zmp_sole[3], zmp_world[3], normal force, valid),
  //   controller state[nc] (the registered controller's saveState()).
  // Every entry is a double that holds its value exactly (integers < 2^53).
  std::size_t stateSize() const;
  // Writes stateSize() doubles. const and allocation-free (the controller
  // writes its state into `out`).
  void getState(double* out) const;
  // Reads stateSize() doubles; validates like restore(). On failure returns
  // false with the message in lastError() and leaves the state unchanged.
  bool setState(const double* in, std::size_t size);

  // 64-bit FNV-1a over the exact bits of the state (t, step, q, v, contact
  // anchors and states, held commands, controller state, noise generator). The
  // held sensor readings are not hashed: they follow from that state (logs
  // compare them separately).
  std::uint64_t stateHash() const;

  // External inputs (from another tool): a wrench on a body for the next step,
  // world axes about the body's origin (as the engine's fext; forceAtOffset
  // builds one from a force at a point). Cleared after each successful step and
  // by reset, restore and setState; kept by a diverged step.
  void applyExternalWrench(int body, const Force& f);

 private:
  void evaluate(const VecX& q, const VecX& v, double t, bool update_anchors, VecX& qdd);
  // The two halves of evaluate(): kinematics + contact (+ sensors), then
  // actuators + ABA.
  void evaluateContact(const VecX& q, const VecX& v, double t, bool update_anchors);
  void evaluateDynamics(const VecX& q, const VecX& v, VecX& qdd);
  // Checks q and v for this model (sizes, finite, unit quaternion); "" when
  // good, else the message. reset() and validate() share it.
  std::string checkQV(const VecX& q, const VecX& v) const;
  // Validates a state against this world; "" when good, else the message.
  std::string validate(const SimState& s) const;
  void readSensors();
  void addSensorNoise();
  void clearSensors();
  // Drops the inputs pending for the next step (external wrenches, an open step1):
  // after reset, restore and setState the future depends on the state alone.
  void clearInputs();
  // Puts back what step1() and the controller changed (a diverged step).
  void undoStep();
  void computeActuatorTorques(const VecX& q, const VecX& v);
  void integrate(const VecX& q, const VecX& vdt, VecX& out) const;
  bool checkState();  // false (error_ set) on divergence
  StepStatus advance();  // step2()'s work after step1()
  // Base position rate R v_B in world axes (zero for a fixed base).
  Vec3 baseRate(const VecX& q, const VecX& v) const;
  // One RK4 stage from the step's start: q (+) h vprev (the base turned by the
  // rotation vector phi instead, see step()), v + h aprev, evaluated at time t
  // into vout/aout; returns the stage's base position rate.
  Vec3 rk4Stage(double h, const VecX& vprev, const VecX& aprev, const Vec3& phi, double t, VecX& vout, VecX& aout);

  Model model_;
  Data data_;
  std::shared_ptr<const Ground> ground_;
  ContactModel contact_;
  std::vector<ActuatorSpec> actuators_;
  std::vector<int> act_v_, act_q_;       // velocity / configuration index per actuator
  std::vector<double> act_gain_, act_limit_;
  std::vector<int> sensor_frame_;        // per sole: model frame of the F/T sensor
  WorldConfig config_;
  Controller* controller_ = nullptr;
  bool implicit_ = false;                // implicit servo damping in use (Euler)

  SimState state_;
  std::vector<SoleWrench> wrenches_;
  std::vector<GeometryContact> geom_contacts_;
  std::vector<Force> fext_, fuser_;
  VecX tau_;
  // RK4 / integration scratch.
  VecX q1_, v1_, a1_, a2_, a3_, a4_, v2_, v3_, v4_, vavg_, qtmp_;
  SimState scratch_;                     // setState()'s preallocated reading buffer
  SimState backup_;                      // what step1() saw (contact, commands, rng, sensors,
                                         // controller): restored when the step diverges
  Controller* backup_controller_ = nullptr;  // the controller whose state backup_ holds
  bool step1_done_ = false;              // step1() ran for the current state
  std::string error_;                    // message of the last divergence / setState failure
};

// FNV-1a over raw bytes, chainable.
std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 1469598103934665603ULL);

}  // namespace fulcrum::sim
