// Level-1 seam (docs/protocols.md, "Laser simulators"): a ModbusClient that talks to an in-process RBL-1
// LaserSimDevice, with faults injected as plain fields (timeouts before or after a write is
// applied, bad data, exceptions, lost link, dropped writes). Also backs `sim:laser`.
#pragma once

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ramanbench/instruments/clock.hpp"
#include "ramanbench/instruments/laser_sim_device.hpp"
#include "ramanbench/instruments/modbus_client.hpp"

namespace ramanbench::instruments {

struct FakeLinkFaults {
  int timeouts = 0;                        // next N transactions time out before reaching the device
  int timeouts_after_write = 0;            // next N writes reach the device, but the reply is lost
  int bad_data = 0;                        // next N transactions answer garbage (EMBBADDATA)
  std::optional<ModbusFailure> exception;  // next transaction answers this exception
  int exceptions = 0;                      // ... this many times
  bool link_down = false;                  // every call fails: link lost; connect refused
  int dropped_emission_writes = 0;         // next N EMISSION_ENABLE writes are acknowledged but not applied
};

struct FakeLaserLink {
  FakeLaserLink(Clock& clock_ref, LaserSimConfig config) : clock(clock_ref), device(config, clock_ref.now()) {}
  Clock& clock;
  std::mutex mutex;
  LaserSimDevice device;
  FakeLinkFaults faults;
  ModbusTransport transport = ModbusTransport::tcp;
  // Counters and a log ("r IR 0x8", "w coil 0=1", "connect", "flush") for assertions.
  int connects = 0;
  int flushes = 0;
  int transactions = 0;
  std::vector<std::string> log;
};

std::unique_ptr<ModbusClient> make_fake_modbus_client(std::shared_ptr<FakeLaserLink> link);

}  // namespace ramanbench::instruments
