// A simulated PWR-SEN sensor as a hidraw device for umockdev: the sysfs tree hidapi's hidraw
// backend enumerates (usb_device -> usb_interface -> hid -> hidraw), a /dev/hidrawN node
// backed by a pty whose master end a pump thread serves from the SimPowerSensor, and an
// ioctl handler for the hidraw ioctls (report descriptor, raw info, name, phys).
#pragma once

#include <memory>
#include <string>

#include "ramanbench/instruments/power_meter_sim.hpp"

typedef struct _UMockdevTestbed UMockdevTestbed;

namespace ramanbench::hidtest {

// The .umockdev text of `sensor` plugged in for the `generation`-th time: a replug gets a new
// USB port, HID instance and hidraw minor, as the kernel gives it.
std::string umockdev_hid_description(const instruments::SimPowerSensor& sensor, int generation);

class UmockdevHidDevice {
 public:
  UmockdevHidDevice(UMockdevTestbed* testbed, std::shared_ptr<instruments::SimPowerSensor> sensor);
  ~UmockdevHidDevice();
  UmockdevHidDevice(const UmockdevHidDevice&) = delete;
  UmockdevHidDevice& operator=(const UmockdevHidDevice&) = delete;

  // Adds the device and starts serving it; false (and error()) when umockdev refuses.
  bool plug();
  // The sensor goes away: the pty master closes (hidapi sees a hang-up), the sysfs tree and
  // the ioctl handler are removed.
  void unplug();
  [[nodiscard]] bool plugged() const;
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] std::string devnode() const;  // /dev/hidrawN of the current generation
  // hidraw ioctls the handler answered.
  [[nodiscard]] std::uint64_t ioctls_served() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  std::string error_;
};

}  // namespace ramanbench::hidtest
