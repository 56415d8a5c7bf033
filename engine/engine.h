// Fulcrum: the one header an embedder needs for the rigid-body engine.
#pragma once

#include "engine/spatial/spatial.h"
#include "engine/model/model.h"
#include "engine/model/data.h"
#include "engine/algorithms/kinematics.h"
#include "engine/algorithms/rnea.h"
#include "engine/algorithms/crba.h"
#include "engine/algorithms/aba.h"
#include "engine/algorithms/centroidal.h"
#include "engine/version.h"
