// The neutral boundary between a robot (simulated or real) and its controllers:
// what the sensors read, what the actuators are told, and a description of the
// robot's actuators and soles. fulcrum::sim's World implements it; the
// controllers of fulcrum::control are written against it alone, so they run on
// any robot that can fill a SensorReadings and act on a Commands.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "fulcrum/engine/model.h"
#include "fulcrum/engine/spatial.h"

namespace fulcrum {

enum class ActuatorMode : unsigned char { Passive = 0, Torque = 1, Velocity = 2, Position = 3 };
const char* actuatorModeName(ActuatorMode m);

// Commands held between controller updates, one per actuator (the robot's
// actuator order).
struct Commands {
  std::vector<double> value;      // torque [N m], w_d [rad/s] or q_d [rad]
  std::vector<double> rate;       // position mode: qdot_d [rad/s]; else unused
};

struct ForceTorqueReading {
  Force wrench_sensor;            // foot -> ground wrench in the sensor frame, about its origin
  Vec3 zmp_sole = Vec3::Zero();   // centre of pressure in the sole frame (z = 0)
  Vec3 zmp_world = Vec3::Zero();
  double normal_force = 0.0;      // along the sole normal, >= 0 when pushing on the ground
  bool valid_zmp = false;         // normal force above the threshold
};

struct SensorReadings {
  double t = 0.0;
  VecX q, v;                      // joint encoders [njoints], engine joint order
  Quat base_orientation = Quat::Identity();  // IMU (root link), world
  Vec3 base_angular_velocity = Vec3::Zero(); // IMU gyro, root-link axes
  std::vector<ForceTorqueReading> ft;        // one per sole
};

// The interface controllers implement.
class Controller {
 public:
  virtual ~Controller() = default;
  // Called at the control rate; writes commands in place (no allocation please).
  virtual void update(const SensorReadings& sensors, Commands& commands) = 0;
  // Internal state for checkpoints, the flat state and state hashes (default:
  // stateless). stateSize() is the number of doubles; saveState writes exactly
  // that many into `out` and restoreState reads as many from `in`. The World
  // calls saveState at every step (to undo a diverged step) and from its const
  // queries (stateSize, getState, stateHash), so saveState and stateSize must
  // not change the controller and must not allocate; the size must not change
  // while the controller is registered.
  virtual std::size_t stateSize() const { return 0; }
  virtual void saveState(double* out) const { (void)out; }
  virtual void restoreState(const double* in) { (void)in; }
};

// What a controller needs to know of the robot besides its Model.
struct ActuatorInfo {
  std::string joint;              // the joint it drives
  ActuatorMode mode = ActuatorMode::Velocity;
};

struct SoleInfo {
  std::string name;               // e.g. "left_sole"
  std::string frame;              // model frame the sole is attached to
  Transform placement;            // sole frame in that frame (origin at the sole centre, z out of the foot)
  std::string sensor_frame;       // model frame of the sole's force/torque sensor
  double length = 0.0, width = 0.0;
};

struct RobotInterface {
  std::vector<ActuatorInfo> actuators;   // Commands order
  std::vector<SoleInfo> soles;           // SensorReadings::ft order
  double control_period = 1e-3;          // [s] between controller updates

  int actuatorIndex(const std::string& joint) const;  // -1 when none
  int soleIndex(const std::string& name) const;       // -1 when none
};

}  // namespace fulcrum
