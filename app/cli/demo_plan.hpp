// The demo's instruments and plan: a widely tunable RBL-1 laser simulator (one source for the
// paper's 325-1100 nm) and the Rb-film excitation sweep with a UV, a NIR silicon and an
// InGaAs spectrometer, written out as an ordinary plan file the user can rerun.
#pragma once

#include <filesystem>
#include <string>

#include "ramanbench/instruments/laser_sim_device.hpp"

namespace ramanbench::cli {

instruments::LaserSimConfig demo_laser_config();
std::string demo_plan_text(const std::string& laser_uri, const std::filesystem::path& calibration_result);

}  // namespace ramanbench::cli
