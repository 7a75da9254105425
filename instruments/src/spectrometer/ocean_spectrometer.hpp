// Ocean Optics legacy-protocol (OOI) driver over the USB transport seam: USB2000+, USB4000.
#pragma once

#include <memory>

#include "spectrometer/ocean_model.hpp"
#include "ramanbench/instruments/spectrometer.hpp"
#include "ramanbench/instruments/usb_transport.hpp"

namespace ramanbench::instruments {

// Opens the device: initialise, status (link speed -> spectrum endpoint), EEPROM (serial,
// wavelength and nonlinearity coefficients, saturation). Fails on a model not in the table.
struct OceanOpenOptions {
  std::chrono::milliseconds init_wait{100};        // the host waits after 0x01 (0 for simulators)
  std::chrono::milliseconds drain_timeout{5};      // per endpoint, when draining stale data on open
  std::chrono::milliseconds timeout_margin{1000};  // read timeout = integration + this
};
Result<std::unique_ptr<Spectrometer>> open_ocean_spectrometer(UsbOpener opener, const OceanOpenOptions& options = {});

// Frame decoding, exposed for tests: length and sync byte checked, pixels little-endian.
Result<std::vector<std::uint16_t>> decode_ocean_frame(std::span<const std::uint8_t> frame, std::size_t pixels);

// EEPROM slot reply (17 B: opcode, slot, ASCII NUL-terminated) -> the text.
Result<std::string> decode_ocean_slot(std::span<const std::uint8_t> reply, int slot);
// Strict number parsing of a slot's text; the error names the slot.
Result<double> parse_ocean_slot_number(std::string_view text, int slot);

// Electric dark, then nonlinearity (P evaluated at the dark-corrected value), docs/protocols.md, "Ocean frames and corrections".
struct OceanCorrection {
  bool dark_applied = false;
  bool nonlinearity_applied = false;
  std::string warning;  // why a correction was skipped
};
OceanCorrection correct_ocean_counts(std::vector<double>& counts, std::pair<std::size_t, std::size_t> dark_pixels,
                                     std::span<const double> nonlinearity, bool dark, bool linearise);

}  // namespace ramanbench::instruments
