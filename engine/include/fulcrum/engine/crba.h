// Composite-rigid-body algorithm (RBDA §6.2) in world axes about data.origin, and the
// sparse LTDL factorisation of the mass matrix (RBDA §6.3).
#pragma once

#include "fulcrum/engine/data.h"
#include "fulcrum/engine/model.h"

namespace fulcrum {

// Joint-space inertia matrix M(q), armature on the diagonal. Fills both
// triangles of data.M. Also writes data.oMi, data.ri, data.S, data.Ycrb
// (composite inertias, world axes about data.origin) and data.com.
const MatX& crba(const Model& model, Data& data, const VecX& q);

// Factorises data.M = L^T D L using the tree's sparsity (dof_parent), into
// data.L (unit lower-triangular L below the diagonal, D on it).
// Pre: crba. Throws ModelError if a pivot is not positive.
void factorLTDL(const Model& model, Data& data);

// Solves M x = b in place with the factor from factorLTDL.
void solveLTDL(const Model& model, const Data& data, Eigen::Ref<VecX> b);

}  // namespace fulcrum
