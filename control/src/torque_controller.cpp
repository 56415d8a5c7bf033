#include "fulcrum/control/torque_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fulcrum::control {

ContactTorqueController::ContactTorqueController(TorqueController kind, const TorqueLoopGains& g, double h,
                                                 double omega_limit)
    : kind_(kind), limit_(omega_limit) {
  if (!(omega_limit > 0.0)) throw std::invalid_argument("torque controller: omega_limit must be positive");
  if (kind == TorqueController::OneDof) {
    c_ = DiscreteSystem(g.C, h);
  } else {
    c_ = DiscreteSystem(g.CB, h);
    ca_ = DiscreteSystem(g.CA, h);
  }
}

double ContactTorqueController::update(double tau_desired, double tau_measured) {
  const double e = tau_desired - tau_measured;
  if (kind_ == TorqueController::OneDof) return c_.step(e, -limit_, limit_);
  // w_d = C_B e - C_A tau, limited: bound the C_B part so that the sum stays inside.
  const double ya = ca_.step(tau_measured);
  const double yb = c_.step(e, -limit_ + ya, limit_ + ya);
  return yb - ya;
}

void ContactTorqueController::reset() {
  c_.reset();
  ca_.reset();
}

double* ContactTorqueController::saveState(double* out) const {
  out = std::copy(c_.state().begin(), c_.state().end(), out);
  return std::copy(ca_.state().begin(), ca_.state().end(), out);
}

const double* ContactTorqueController::restoreState(const double* in) {
  in = c_.setState(in);
  return ca_.setState(in);
}

}  // namespace fulcrum::control
