// Ground surfaces whose pose may move with time.
//
// A ground is the plane z = 0 of a ground frame G, its normal +z_G pointing out
// of the ground. evaluate(t) gives the pose of G in the world and its velocity
// [w; v_G]: the angular velocity and the velocity of G's origin, world axes (a
// ground point x moves at v_G + w x (x - p_G)). Implementations must be
// pure functions of t (no state), so replays and checkpoints need only t.
#pragma once

#include <vector>

#include "fulcrum/engine/spatial.h"

namespace fulcrum::sim {

class Ground {
 public:
  virtual ~Ground() = default;
  virtual void evaluate(double t, Transform& X_WG, Motion& v_WG) const = 0;
  // A short name for logs ("static", "tilting", "scripted").
  virtual const char* kind() const = 0;
};

// A fixed plane (default: z = 0 of the world).
class StaticGround : public Ground {
 public:
  StaticGround() = default;
  explicit StaticGround(const Transform& X_WG) : X_(X_WG) {}
  void evaluate(double, Transform& X_WG, Motion& v_WG) const override {
    X_WG = X_;
    v_WG = Motion::Zero();
  }
  const char* kind() const override { return "static"; }

 private:
  Transform X_;
};

// A plane tilting about a world axis through a pivot: angle(t) = A sin(2 pi f t + phase).
// The paper's moving floor is A = 15 deg, f = 1 Hz, about the y axis.
class TiltingGround : public Ground {
 public:
  TiltingGround(const Vec3& axis, const Vec3& pivot, double amplitude_rad, double frequency_hz, double phase_rad = 0.0,
                const Transform& base = Transform::Identity());
  void evaluate(double t, Transform& X_WG, Motion& v_WG) const override;
  const char* kind() const override { return "tilting"; }
  double angle(double t) const;

 private:
  Vec3 axis_, pivot_;
  double amp_, freq_, phase_;
  Transform base_;
};

// A scripted pose curve: keyframes (time, position, roll-pitch-yaw), interpolated
// with a cubic Hermite (Catmull-Rom) in position and rpy, held constant outside.
class ScriptedGround : public Ground {
 public:
  struct Key {
    double t;
    Vec3 position;
    Vec3 rpy;
  };
  explicit ScriptedGround(std::vector<Key> keys);  // throws std::invalid_argument
  void evaluate(double t, Transform& X_WG, Motion& v_WG) const override;
  const char* kind() const override { return "scripted"; }

 private:
  void sample(double t, Vec3& p, Vec3& rpy, Vec3& dp, Vec3& drpy) const;
  std::vector<Key> keys_;
};

// Rotation from roll-pitch-yaw (URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)).
Mat3 rpyToMatrix(const Vec3& rpy);

}  // namespace fulcrum::sim
