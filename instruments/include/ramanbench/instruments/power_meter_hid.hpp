// The PWR-SEN driver over any HID transport (hid_transport.hpp), and HID power-meter discovery.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ramanbench/instruments/clock.hpp"
#include "ramanbench/instruments/discovery.hpp"
#include "ramanbench/instruments/hid_transport.hpp"
#include "ramanbench/instruments/power_meter.hpp"

namespace ramanbench::instruments {

struct PwrSenOptions {
  std::string uri;  // for messages and the identity
  PowerMeterProfile profile = PowerMeterProfile::optical;
  HidTimeout reply_timeout{1000};  // low-noise conversions take ~100 ms; generous margin
  Clock::Duration poll_interval = std::chrono::milliseconds(200);  // 5 Hz [D]
  std::shared_ptr<Clock> clock;                                    // default: the steady clock
  int drain_limit = 16;                                            // stale reports discarded before each request
};

// Opens the transport, drains stale reports, reads model and serial, sets low-noise mode.
Result<std::unique_ptr<PowerMeter>> open_pwrsen_power_meter(HidOpener opener, PwrSenOptions options);

// `ramanbench devices`: attached PWR-SEN sensors with the URI that opens each one.
std::vector<DiscoveredDevice> discover_power_meters();
// udev rules giving users access to the sensors' /dev/hidrawN (docs/protocols.md, "udev rules").
std::string power_meter_udev_rules();

}  // namespace ramanbench::instruments
