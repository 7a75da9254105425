// The hidraw mock: sysfs description, pty-backed node and its pump thread, hidraw ioctls.
// The pty is a byte stream, not a report pipe: the pump frames the host's writes into 65-byte
// buffers (report ID + 64 bytes, what hidapi writes for this device) and writes each reply
// in one piece, so each of hidapi's 64-byte reads gets exactly one report.
#include "hid_mock.hpp"

#include <fcntl.h>
#include <linux/hidraw.h>
#include <poll.h>
#include <pty.h>
#include <sys/eventfd.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <umockdev.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "power/power_meter_codec.hpp"

namespace ramanbench::hidtest {

using instruments::SimHidRead;
using instruments::SimPowerSensor;

namespace {

struct Names {
  int port;
  int instance;
  int minor;
  std::string usb;     // sysfs path of the usb_device
  std::string hid;     // the hid device's name
  std::string hidraw;  // "hidrawN"
};

Names names_for(int generation) {
  Names n;
  n.port = 2 + generation;
  n.instance = 1 + generation;
  n.minor = generation;
  n.usb = "/devices/pci0000:00/0000:00:14.0/usb1/1-" + std::to_string(n.port);
  char hid[32];
  std::snprintf(hid, sizeof hid, "0003:20CE:0011.%04X", static_cast<unsigned>(n.instance));
  n.hid = hid;
  n.hidraw = "hidraw" + std::to_string(n.minor);
  return n;
}

std::string hex(const std::vector<std::uint8_t>& bytes) {
  std::string s;
  char h[3];
  for (auto b : bytes) {
    std::snprintf(h, sizeof h, "%02X", b);
    s += h;
  }
  return s;
}

}  // namespace

std::string umockdev_hid_description(const SimPowerSensor& sensor, int generation) {
  const auto& d = sensor.description();
  const Names n = names_for(generation);
  const std::string intf = n.usb + "/1-" + std::to_string(n.port) + ":1.0";
  const std::string hid = intf + "/" + n.hid;
  char rel[8];
  std::snprintf(rel, sizeof rel, "%04x", d.release_number);
  std::ostringstream o;
  o << "P: " << n.usb << "\n"
    << "E: DEVTYPE=usb_device\nE: SUBSYSTEM=usb\nE: BUSNUM=001\nE: DEVNUM=" << 10 + generation << "\n"
    << "A: idVendor=20ce\\n\nA: idProduct=0011\\n\nA: bcdDevice=" << rel << "\\n\n"
    << "A: manufacturer=" << d.manufacturer << "\\n\nA: product=" << d.product << "\\n\nA: serial=" << d.serial
    << "\\n\n"
    << "A: busnum=1\\n\nA: devnum=" << 10 + generation << "\\n\nA: speed=12\\n\n\n"
    << "P: " << intf << "\n"
    << "E: DEVTYPE=usb_interface\nE: SUBSYSTEM=usb\nE: INTERFACE=3/0/0\n"
    << "A: bInterfaceClass=03\\n\nA: bInterfaceNumber=00\\n\n\n"
    << "P: " << hid << "\n"
    << "E: SUBSYSTEM=hid\nE: HID_ID=0003:000020CE:00000011\nE: HID_NAME=" << d.manufacturer << " " << d.product << "\n"
    << "E: HID_UNIQ=" << d.serial << "\nE: HID_PHYS=usb-0000:00:14.0-" << n.port << "/input0\n"
    << "H: report_descriptor=" << hex(SimPowerSensor::report_descriptor())
    << "\n\n"
    // No N: line: the node is a pty this mock owns, linked in by plug().
    << "P: " << hid << "/hidraw/" << n.hidraw << "\n"
    << "E: DEVNAME=/dev/" << n.hidraw << "\nE: SUBSYSTEM=hidraw\n"
    << "A: dev=240:" << n.minor << "\\n\n"
    << "L: device=../../../" << n.hid << "\n";
  return o.str();
}

struct UmockdevHidDevice::Impl {
  UMockdevTestbed* testbed = nullptr;
  std::shared_ptr<SimPowerSensor> sensor;
  UMockdevIoctlBase* handler = nullptr;
  std::atomic<int> generation{-1};  // read by the ioctl handler thread
  bool plugged = false;
  int master = -1;
  int wake = -1;
  std::thread pump;
  std::atomic<std::uint64_t> ioctls{0};
  mutable std::mutex mutex;

  [[nodiscard]] std::string devnode() const { return "/dev/" + names_for(generation).hidraw; }

  static gboolean on_ioctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, gpointer self) {
    return static_cast<Impl*>(self)->handle(client);
  }

  static gboolean reply_bytes(UMockdevIoctlClient* client, const void* data, std::size_t size, int rc) {
    UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
    GError* err = nullptr;
    UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, size, &err);
    if (!d) {
      if (err) g_error_free(err);
      umockdev_ioctl_client_complete(client, -1, EFAULT);
      return TRUE;
    }
    std::memcpy(d->data, data, size);
    g_object_unref(d);
    umockdev_ioctl_client_complete(client, rc, 0);
    return TRUE;
  }

  gboolean handle(UMockdevIoctlClient* client) {
    const gulong request = umockdev_ioctl_client_get_request(client);
    if (_IOC_TYPE(request) != 'H') {
      umockdev_ioctl_client_complete(client, -1, ENOTTY);
      return TRUE;
    }
    ++ioctls;
    if (sensor->unplugged()) {
      umockdev_ioctl_client_complete(client, -1, ENODEV);
      return TRUE;
    }
    const auto rd = SimPowerSensor::report_descriptor();
    const auto& d = sensor->description();
    switch (_IOC_NR(request)) {
      case _IOC_NR(HIDIOCGRDESCSIZE): {
        const int size = static_cast<int>(rd.size());
        return reply_bytes(client, &size, sizeof size, 0);
      }
      case _IOC_NR(HIDIOCGRDESC): {
        hidraw_report_descriptor desc{};
        desc.size = static_cast<__u32>(rd.size());
        std::memcpy(desc.value, rd.data(), rd.size());
        return reply_bytes(client, &desc, sizeof desc, 0);
      }
      case _IOC_NR(HIDIOCGRAWINFO): {
        hidraw_devinfo info{};
        info.bustype = 3;  // BUS_USB
        info.vendor = static_cast<__s16>(d.vendor_id);
        info.product = static_cast<__s16>(d.product_id);
        return reply_bytes(client, &info, sizeof info, 0);
      }
      case 0x04:    // HIDIOCGRAWNAME(len)
      case 0x05: {  // HIDIOCGRAWPHYS(len)
        const std::string text = _IOC_NR(request) == 0x04
                                     ? d.manufacturer + " " + d.product
                                     : "usb-0000:00:14.0-" + std::to_string(names_for(generation).port) + "/input0";
        std::vector<char> buf(_IOC_SIZE(request), 0);
        std::memcpy(buf.data(), text.data(), std::min(text.size(), buf.size() - 1));
        return reply_bytes(client, buf.data(), buf.size(), static_cast<int>(std::min(text.size() + 1, buf.size())));
      }
      default: umockdev_ioctl_client_complete(client, -1, EINVAL); return TRUE;
    }
  }

  // Serves the pty until woken: frames writes, hands them to the sensor, writes replies when
  // the sensor has them ready.
  void run() {
    std::vector<std::uint8_t> in;
    for (;;) {
      // Wake when the next reply is due (to the microsecond), else every 50 ms.
      std::chrono::nanoseconds wait = std::chrono::milliseconds(50);
      for (;;) {
        auto r = sensor->read_report();
        if (r.status == SimHidRead::Status::data) {
          if (::write(master, r.bytes.data(), r.bytes.size()) < 0) break;
          continue;
        }
        if (r.status == SimHidRead::Status::pending)
          wait = std::clamp<std::chrono::nanoseconds>(r.ready_at - sensor->clock().now(), std::chrono::nanoseconds(0),
                                                      wait);
        break;
      }
      const timespec ts{static_cast<time_t>(wait.count() / 1000000000), static_cast<long>(wait.count() % 1000000000)};
      pollfd fds[2] = {{master, POLLIN, 0}, {wake, POLLIN, 0}};
      if (::ppoll(fds, 2, &ts, nullptr) < 0 && errno != EINTR) return;
      if (fds[1].revents & POLLIN) return;
      if (fds[0].revents & POLLIN) {
        std::uint8_t buf[512];
        const auto n = ::read(master, buf, sizeof buf);
        if (n > 0) {
          in.insert(in.end(), buf, buf + n);
          while (in.size() >= instruments::pwrsen::k_write_size) {
            (void)sensor->write_report(std::span<const std::uint8_t>(in.data(), instruments::pwrsen::k_write_size));
            in.erase(in.begin(), in.begin() + static_cast<std::ptrdiff_t>(instruments::pwrsen::k_write_size));
          }
          continue;
        }
      }
      // No client has the node open (the master reads EIO and polls HUP): look again soon.
      if (fds[0].revents & (POLLHUP | POLLERR)) {
        in.clear();
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    }
  }
};

UmockdevHidDevice::UmockdevHidDevice(UMockdevTestbed* testbed, std::shared_ptr<SimPowerSensor> sensor)
    : impl_(std::make_unique<Impl>()) {
  impl_->testbed = testbed;
  impl_->sensor = std::move(sensor);
  impl_->handler = umockdev_ioctl_base_new();
  g_signal_connect(impl_->handler, "handle-ioctl", G_CALLBACK(&Impl::on_ioctl), impl_.get());
}

UmockdevHidDevice::~UmockdevHidDevice() {
  unplug();
  g_object_unref(impl_->handler);
}

bool UmockdevHidDevice::plug() {
  std::lock_guard lock(impl_->mutex);
  if (impl_->plugged) return true;
  ++impl_->generation;
  GError* err = nullptr;
  const auto text = umockdev_hid_description(*impl_->sensor, impl_->generation);
  if (!umockdev_testbed_add_from_string(impl_->testbed, text.c_str(), &err)) {
    error_ = std::string("add_from_string: ") + (err ? err->message : "?");
    if (err) g_error_free(err);
    return false;
  }
  int slave = -1;
  char name[256] = {};
  if (::openpty(&impl_->master, &slave, name, nullptr, nullptr) != 0) {
    error_ = std::string("openpty: ") + std::strerror(errno);
    return false;
  }
  // Raw: no echo, no line buffering, no CR/LF translation of report bytes.
  termios tio{};
  ::tcgetattr(impl_->master, &tio);
  ::cfmakeraw(&tio);
  ::tcsetattr(impl_->master, TCSANOW, &tio);
  ::close(slave);
  gchar* root = umockdev_testbed_get_root_dir(impl_->testbed);  // a copy the caller frees
  const std::string node = std::string(root) + impl_->devnode();
  g_free(root);
  ::unlink(node.c_str());
  if (::symlink(name, node.c_str()) != 0) {
    error_ = "symlink " + node + ": " + std::strerror(errno);
    return false;
  }
  if (!umockdev_testbed_attach_ioctl(impl_->testbed, impl_->devnode().c_str(), impl_->handler, &err)) {
    error_ = std::string("attach_ioctl: ") + (err ? err->message : "?");
    if (err) g_error_free(err);
    return false;
  }
  impl_->wake = ::eventfd(0, EFD_CLOEXEC);
  impl_->sensor->set_unplugged(false);
  impl_->plugged = true;
  impl_->pump = std::thread([this] { impl_->run(); });
  return true;
}

void UmockdevHidDevice::unplug() {
  std::lock_guard lock(impl_->mutex);
  if (!impl_->plugged) return;
  impl_->sensor->set_unplugged(true);
  const std::uint64_t one = 1;
  (void)::write(impl_->wake, &one, sizeof one);
  impl_->pump.join();
  ::close(impl_->wake);
  ::close(impl_->master);  // the host's open node now reads as hung up
  impl_->master = -1;
  umockdev_testbed_detach_ioctl(impl_->testbed, impl_->devnode().c_str(), nullptr);
  umockdev_testbed_remove_device(impl_->testbed, ("/sys" + names_for(impl_->generation).usb).c_str());
  impl_->plugged = false;
}

bool UmockdevHidDevice::plugged() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->plugged;
}

std::string UmockdevHidDevice::devnode() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->devnode();
}

std::uint64_t UmockdevHidDevice::ioctls_served() const { return impl_->ioctls.load(); }

}  // namespace ramanbench::hidtest
