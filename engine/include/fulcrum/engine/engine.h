// Fulcrum: the one header an embedder needs for the rigid-body engine.
#pragma once

#include "fulcrum/engine/spatial.h"
#include "fulcrum/engine/model.h"
#include "fulcrum/engine/data.h"
#include "fulcrum/engine/kinematics.h"
#include "fulcrum/engine/rnea.h"
#include "fulcrum/engine/crba.h"
#include "fulcrum/engine/aba.h"
#include "fulcrum/engine/centroidal.h"
#include "fulcrum/engine/robot_io.h"
#include "fulcrum/engine/inputs.h"
#include "fulcrum/engine/numbers.h"
#include "fulcrum/version.h"
