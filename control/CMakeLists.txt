# Controllers (contact torque, balance) are added by the control milestone.
