// Strapdown mechanisation in the local NED frame on the WGS-84 ellipsoid: attitude,
// velocity and position updates from one IMU interval, with the two-sample coning and
// sculling corrections, Earth rate, transport rate and normal gravity (Shin 2005; the
// KF-GINS algorithm document; Groves 2013 ch. 5).
#pragma once

#include "ramanbench/calibration/ins/nav_types.hpp"

namespace ramanbench::calibration::ins {

// Advances `state` (at inc.t_s - inc.dt_s) to inc.t_s. `prev_inc` is the previous
// increment, used by the two-sample corrections (pass a zero increment at the start).
// Increments must already be corrected for the estimated sensor errors.
NavState mechanize(const NavState& state, const ImuIncrement& prev_inc, const ImuIncrement& inc);

}  // namespace ramanbench::calibration::ins
