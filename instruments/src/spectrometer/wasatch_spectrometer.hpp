// Wasatch Photonics driver over the USB transport seam: FX2 (24aa:1000, 2000) and ARM
// (24aa:4000) spectrometers with the built-in laser, interlock, watchdog and TEC.
#pragma once

#include <memory>

#include "ramanbench/instruments/spectrometer.hpp"
#include "ramanbench/instruments/usb_transport.hpp"
#include "spectrometer/wasatch_model.hpp"

namespace ramanbench::instruments {

// Opens the device: reads the eight EEPROM pages, turns the laser off, enables the TEC where
// present, applies the default integration time.
Result<std::unique_ptr<Spectrometer>> open_wasatch_spectrometer(UsbOpener opener);

}  // namespace ramanbench::instruments
