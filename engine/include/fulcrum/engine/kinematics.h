// Forward kinematics: body poses, velocities and accelerations, frame poses.
//
// Writes: data.origin, data.oMi, data.ri, data.S, data.S0, data.oMf
//         (updateFramePlacements), data.com; with v data.v and the in-pass
//         centroidal quantities data.vcom, data.hO, data.hg; with v and a data.c, data.a.
// Pre:    q.size() == nq (quaternion normalised internally), v.size() == a.size() == nv.
// Spatial outputs (S, v, a, hO) are in world axes about data.origin, the world
// position of body 0's frame (data.h); poses oMi and oMf are world poses.
#pragma once

#include "fulcrum/engine/data.h"
#include "fulcrum/engine/model.h"

namespace fulcrum {

void forwardKinematics(const Model& model, Data& data, const VecX& q);
void forwardKinematics(const Model& model, Data& data, const VecX& q, const VecX& v);
void forwardKinematics(const Model& model, Data& data, const VecX& q, const VecX& v, const VecX& a);

// data.oMf from data.oMi (call after forwardKinematics).
void updateFramePlacements(const Model& model, Data& data);

// Velocity of a frame: [angular; linear velocity of the frame origin], world axes.
// Pre: forwardKinematics with v and updateFramePlacements.
Motion frameVelocityWorldAligned(const Model& model, const Data& data, int frame);

// Classical acceleration of a frame origin and the angular acceleration, world axes.
// Pre: forwardKinematics with v and a, and updateFramePlacements.
Motion frameAccelerationWorldAligned(const Model& model, const Data& data, int frame);

// World-aligned Jacobian of a frame (6 x nv): [w; v_origin] = J qdot.
// Writes data.J. Pre: forwardKinematics(q) and updateFramePlacements.
void frameJacobian(const Model& model, Data& data, int frame);

}  // namespace fulcrum
