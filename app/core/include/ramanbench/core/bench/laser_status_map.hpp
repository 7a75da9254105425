// The laser worker's snapshot as the GUI's LaserStatus: states, interlock and faults mapped
// one to one (an unreadable interlock stays NOT READABLE, an unread state stays UNKNOWN).
#pragma once

#include "ramanbench/core/laser_worker.hpp"
#include "ramanbench/core/ui_model.hpp"

namespace ramanbench::core::bench {

LaserState to_ui(instruments::LaserState s);

// `operator_armed` is the bench's record of the operator's Arm/Disarm; setpoints are the
// last ones the bench sent (the driver does not read them back).
LaserStatus to_ui_status(const LaserSnapshot& snapshot, bool operator_armed, double power_setpoint_mw,
                         double wavelength_setpoint_nm);

}  // namespace ramanbench::core::bench
