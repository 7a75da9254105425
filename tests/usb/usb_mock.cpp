// usbdevfs served from a SimUsbDevice through umockdev's ioctl handler ("handle-ioctl").
// URBs are kept with the ioctl-data objects umockdev resolved at submit time; a reap fills
// status, length and buffer of one finished URB and points the client's reap pointer at it
// (umockdev writes everything back when the reap completes). Control and bulk OUT URBs finish
// at submit; bulk IN URBs finish once the model has bytes ready on that endpoint.
#include "usb_mock.hpp"

#include <atomic>
#include <linux/usbdevice_fs.h>
#include <sys/ioctl.h>
#include <umockdev.h>

#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <list>
#include <mutex>
#include <optional>
#include <sstream>

namespace ramanbench::usbtest {

using instruments::SimBulkIn;
using instruments::SimUsbDevice;
using instruments::UsbErrc;

namespace {

constexpr std::uint32_t k_caps = USBDEVFS_CAP_BULK_CONTINUATION | USBDEVFS_CAP_NO_PACKET_SIZE_LIM |
                                 USBDEVFS_CAP_REAP_AFTER_DISCONNECT | USBDEVFS_CAP_ZERO_PACKET;

int urb_status_of(UsbErrc e) {
  switch (e) {
    case UsbErrc::stall: return -EPIPE;
    case UsbErrc::no_device: return -ESHUTDOWN;
    case UsbErrc::overflow: return -EOVERFLOW;
    case UsbErrc::timeout: return -ETIMEDOUT;
    default: return -EPROTO;
  }
}

struct Urb {
  UMockdevIoctlData* urb_data = nullptr;  // our reference, released when reaped
  UMockdevIoctlData* buffer = nullptr;
  gulong client_addr = 0;
  unsigned char type = 0;
  unsigned char endpoint = 0;
  int buffer_length = 0;
  bool finished = false;
  bool discarded = false;
  int status = 0;
  int actual = 0;
};

}  // namespace

struct UmockdevUsbDevice::Impl {
  UMockdevTestbed* testbed = nullptr;
  UMockdevIoctlBase* handler = nullptr;
  std::shared_ptr<SimUsbDevice> device;
  std::string devnode;
  std::string description;
  std::string syspath;                // /sys + the description's P: path
  std::atomic<bool> attached{false};  // in the testbed; a removed device answers ENODEV, as the kernel does
  std::mutex mutex;
  std::list<Urb> urbs;
  int empty_reaps = 0;
  std::uint64_t submitted = 0;

  static gboolean on_ioctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, gpointer self) {
    return static_cast<Impl*>(self)->handle(client);
  }

  static void finish_with(Urb& u, std::size_t actual, int status) {
    u.finished = true;
    u.actual = static_cast<int>(actual);
    u.status = status;
  }

  void run_at_submit(Urb& u) {
    auto* buf = u.buffer ? u.buffer->data : nullptr;
    if (u.type == USBDEVFS_URB_TYPE_CONTROL) {
      if (!buf || u.buffer_length < 8) return finish_with(u, 0, -EINVAL);
      instruments::ControlSetup s{buf[0], buf[1], static_cast<std::uint16_t>(buf[2] | (buf[3] << 8)),
                                  static_cast<std::uint16_t>(buf[4] | (buf[5] << 8))};
      const std::size_t w_length = static_cast<std::size_t>(buf[6] | (buf[7] << 8));
      const std::size_t room = static_cast<std::size_t>(u.buffer_length) - 8;
      if ((s.request_type & 0x80) != 0) {
        auto r = device->control(s, {}, std::min(w_length, room));
        if (!r) return finish_with(u, 0, urb_status_of(r.error().code));
        std::memcpy(buf + 8, r->data(), r->size());
        return finish_with(u, r->size(), 0);
      }
      auto r = device->control(s, std::span<const std::uint8_t>(buf + 8, std::min(w_length, room)), 0);
      if (!r) return finish_with(u, 0, urb_status_of(r.error().code));
      return finish_with(u, std::min(w_length, room), 0);
    }
    if ((u.endpoint & 0x80) == 0) {
      auto r = device->bulk_out(
          u.endpoint, std::span<const std::uint8_t>(buf, buf ? static_cast<std::size_t>(u.buffer_length) : 0));
      if (!r) return finish_with(u, 0, urb_status_of(r.error().code));
      return finish_with(u, static_cast<std::size_t>(u.buffer_length), 0);
    }
    // bulk IN: finishes in poll_in once the model has bytes ready
  }

  // Polls a bulk IN URB; `ready_at` gets the earliest time a pending frame becomes ready.
  void poll_in(Urb& u, std::optional<instruments::SimTime>& ready_at) {
    if (u.finished || u.discarded || (u.endpoint & 0x80) == 0) return;
    auto r = device->bulk_in(u.endpoint, static_cast<std::size_t>(u.buffer_length));
    switch (r.status) {
      case SimBulkIn::Status::pending:
        if (!ready_at || r.ready_at < *ready_at) ready_at = r.ready_at;
        return;
      case SimBulkIn::Status::data:
        std::memcpy(u.buffer->data, r.bytes.data(), r.bytes.size());
        return finish_with(u, r.bytes.size(), 0);
      case SimBulkIn::Status::stall: return finish_with(u, 0, -EPIPE);
      case SimBulkIn::Status::overflow: return finish_with(u, 0, -EOVERFLOW);
      case SimBulkIn::Status::no_device: return finish_with(u, 0, -ESHUTDOWN);
      default: return;
    }
  }

  gboolean handle(UMockdevIoctlClient* client) {
    const gulong request = umockdev_ioctl_client_get_request(client);
    UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
    std::lock_guard lock(mutex);
    const bool gone = device->unplugged() || !attached.load();
    switch (request) {
      case USBDEVFS_GET_CAPABILITIES: {
        GError* err = nullptr;
        UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(std::uint32_t), &err);
        if (!d) return fail_resolve(client, err);
        std::memcpy(d->data, &k_caps, sizeof k_caps);
        g_object_unref(d);
        umockdev_ioctl_client_complete(client, 0, 0);
        return TRUE;
      }
      case USBDEVFS_CLAIMINTERFACE:
      case USBDEVFS_DISCONNECT_CLAIM:  // libusb's auto-detach claims through this
      case USBDEVFS_RELEASEINTERFACE:
      case USBDEVFS_CLEAR_HALT:
      case USBDEVFS_RESETEP:
      case USBDEVFS_RESET:
      case USBDEVFS_SETINTERFACE:
      case USBDEVFS_SETCONFIGURATION:
        if (gone) {
          umockdev_ioctl_client_complete(client, -1, ENODEV);
        } else {
          umockdev_ioctl_client_complete(client, 0, 0);
        }
        return TRUE;
      case USBDEVFS_GETDRIVER:
      case USBDEVFS_IOCTL:                                    // (disconnect a kernel driver)
        umockdev_ioctl_client_complete(client, -1, ENODATA);  // no kernel driver bound
        return TRUE;
      case USBDEVFS_SUBMITURB: return submit(client, arg, gone);
      case USBDEVFS_DISCARDURB: {
        gulong addr = 0;
        std::memcpy(&addr, arg->data, sizeof addr);
        for (auto& u : urbs)
          if (u.client_addr == addr && !u.finished) {
            u.discarded = true;
            umockdev_ioctl_client_complete(client, 0, 0);
            return TRUE;
          }
        umockdev_ioctl_client_complete(client, -1, EINVAL);
        return TRUE;
      }
      case USBDEVFS_REAPURB:
      case USBDEVFS_REAPURBNDELAY: return reap(client, arg, gone);
      default: umockdev_ioctl_client_complete(client, -1, ENOTTY); return TRUE;
    }
  }

  static gboolean fail_resolve(UMockdevIoctlClient* client, GError* err) {
    if (err) g_error_free(err);
    umockdev_ioctl_client_complete(client, -1, EFAULT);
    return TRUE;
  }

  gboolean submit(UMockdevIoctlClient* client, UMockdevIoctlData* arg, bool gone) {
    if (gone) {
      umockdev_ioctl_client_complete(client, -1, ENODEV);
      return TRUE;
    }
    GError* err = nullptr;
    UMockdevIoctlData* ud = umockdev_ioctl_data_resolve(arg, 0, sizeof(usbdevfs_urb), &err);
    if (!ud) return fail_resolve(client, err);
    usbdevfs_urb urb;
    std::memcpy(&urb, ud->data, sizeof urb);
    Urb u;
    u.urb_data = ud;
    u.client_addr = ud->client_addr;
    u.type = urb.type;
    u.endpoint = urb.endpoint;
    u.buffer_length = urb.buffer_length;
    if (urb.buffer_length > 0) {
      u.buffer =
          umockdev_ioctl_data_resolve(ud, offsetof(usbdevfs_urb, buffer), static_cast<gsize>(urb.buffer_length), &err);
      if (!u.buffer) {
        g_object_unref(ud);
        return fail_resolve(client, err);
      }
    }
    ++submitted;
    run_at_submit(u);
    urbs.push_back(u);
    umockdev_ioctl_client_complete(client, 0, 0);
    return TRUE;
  }

  gboolean reap(UMockdevIoctlClient* client, UMockdevIoctlData* arg, bool gone) {
    std::optional<instruments::SimTime> ready_at;
    if (try_reap(client, arg, ready_at)) return TRUE;
    if (ready_at) {
      // A frame is exposing: wait (at most 1 ms, so an unplug or discard is seen promptly)
      // instead of letting libusb spin, then look once more.
      const auto now = device->clock().now();
      device->clock().sleep_until(std::min(*ready_at, now + std::chrono::milliseconds(1)));
      ready_at.reset();
      if (try_reap(client, arg, ready_at)) return TRUE;
    }
    if (gone && urbs.empty()) {
      umockdev_ioctl_client_complete(client, -1, ENODEV);
      return TRUE;
    }
    // The emulated node always polls ready, so libusb spins on empty reaps: nap now and then.
    if (++empty_reaps >= 100) {
      empty_reaps = 0;
      g_usleep(500);
    }
    umockdev_ioctl_client_complete(client, -1, EAGAIN);
    return TRUE;
  }

  bool try_reap(UMockdevIoctlClient* client, UMockdevIoctlData* arg, std::optional<instruments::SimTime>& ready_at) {
    for (auto it = urbs.begin(); it != urbs.end(); ++it) {
      poll_in(*it, ready_at);
      if (!it->finished && !it->discarded) continue;
      Urb u = *it;
      urbs.erase(it);
      usbdevfs_urb urb;
      std::memcpy(&urb, u.urb_data->data, sizeof urb);
      urb.status = u.discarded && !u.finished ? -ENOENT : u.status;
      urb.actual_length = u.discarded && !u.finished ? 0 : u.actual;
      // Keep the (local) buffer pointer as umockdev set it; only the result fields change.
      std::memcpy(reinterpret_cast<char*>(u.urb_data->data) + offsetof(usbdevfs_urb, status), &urb.status,
                  sizeof urb.status);
      std::memcpy(reinterpret_cast<char*>(u.urb_data->data) + offsetof(usbdevfs_urb, actual_length), &urb.actual_length,
                  sizeof urb.actual_length);
      GError* err = nullptr;
      UMockdevIoctlData* slot = umockdev_ioctl_data_resolve(arg, 0, sizeof(void*), &err);
      if (!slot) {
        // The client passes a pointer to a void* it wants filled; resolve cannot fail here
        // short of a bad client, which we report as EFAULT.
        if (u.buffer) g_object_unref(u.buffer);
        g_object_unref(u.urb_data);
        fail_resolve(client, err);
        return true;
      }
      umockdev_ioctl_data_set_ptr(slot, 0, u.urb_data);
      g_object_unref(slot);
      if (u.buffer) g_object_unref(u.buffer);
      g_object_unref(u.urb_data);
      empty_reaps = 0;
      umockdev_ioctl_client_complete(client, 0, 0);
      return true;
    }
    return false;
  }
};

std::string umockdev_description(const SimUsbDevice& device, int port, int devnum) {
  const auto& d = device.description();
  char ids[64];
  std::snprintf(ids, sizeof ids, "%04x", d.vendor_id);
  const std::string vid = ids;
  std::snprintf(ids, sizeof ids, "%04x", d.product_id);
  const std::string pid = ids;
  std::snprintf(ids, sizeof ids, "bus/usb/001/%03d", devnum);
  const std::string node = ids;
  std::ostringstream o;
  o << "P: /devices/pci0000:00/0000:00:14.0/usb1/1-" << port << "\n"
    << "N: " << node << "\n"
    << "E: DEVNAME=/dev/" << node << "\n"
    << "E: DEVTYPE=usb_device\nE: SUBSYSTEM=usb\n"
    << "E: ID_VENDOR_ID=" << vid << "\nE: ID_MODEL_ID=" << pid << "\n"
    << "E: BUSNUM=001\nE: DEVNUM=" << node.substr(node.size() - 3) << "\n"
    << "A: busnum=1\\n\nA: devnum=" << devnum << "\\n\nA: speed=" << d.speed_mbps << "\\n\n"
    << "A: bConfigurationValue=1\\n\nA: idVendor=" << vid << "\\n\nA: idProduct=" << pid << "\\n\n"
    << "A: serial=" << d.serial << "\\n\n"
    << "H: descriptors=";
  for (auto b : device.descriptors()) {
    char h[3];
    std::snprintf(h, sizeof h, "%02X", b);
    o << h;
  }
  o << "\n";
  return o.str();
}

UmockdevUsbDevice::UmockdevUsbDevice(UMockdevTestbed* testbed, std::shared_ptr<SimUsbDevice> device,
                                     const std::string& description, int devnum)
    : impl_(std::make_unique<Impl>()), device_(std::move(device)) {
  impl_->testbed = testbed;
  impl_->device = device_;
  char node[64];
  std::snprintf(node, sizeof node, "/dev/bus/usb/001/%03d", devnum);
  impl_->devnode = node;
  impl_->description = description;
  const auto p = description.find("P: ");
  impl_->syspath = "/sys" + description.substr(p + 3, description.find('\n', p) - p - 3);
  impl_->handler = umockdev_ioctl_base_new();
  g_signal_connect(impl_->handler, "handle-ioctl", G_CALLBACK(&Impl::on_ioctl), impl_.get());
  ok_ = add_again();
}

bool UmockdevUsbDevice::add_again() {
  GError* err = nullptr;
  if (!umockdev_testbed_add_from_string(impl_->testbed, impl_->description.c_str(), &err)) {
    error_ = std::string("add_from_string: ") + (err ? err->message : "?");
    if (err) g_error_free(err);
    return false;
  }
  if (!umockdev_testbed_attach_ioctl(impl_->testbed, impl_->devnode.c_str(), impl_->handler, &err)) {
    error_ = std::string("attach_ioctl: ") + (err ? err->message : "?");
    if (err) g_error_free(err);
    return false;
  }
  impl_->attached.store(true);
  return true;
}

void UmockdevUsbDevice::remove_from_testbed() {
  if (!impl_->attached.exchange(false)) return;
  umockdev_testbed_uevent(impl_->testbed, impl_->syspath.c_str(), "remove");  // what udev tells libusb's hotplug
  umockdev_testbed_detach_ioctl(impl_->testbed, impl_->devnode.c_str(), nullptr);
  umockdev_testbed_remove_device(impl_->testbed, impl_->syspath.c_str());
}

UmockdevUsbDevice::~UmockdevUsbDevice() {
  if (impl_->handler) {
    if (impl_->attached) umockdev_testbed_detach_ioctl(impl_->testbed, impl_->devnode.c_str(), nullptr);
    g_object_unref(impl_->handler);
  }
  for (auto& u : impl_->urbs) {
    if (u.buffer) g_object_unref(u.buffer);
    g_object_unref(u.urb_data);
  }
}

std::uint64_t UmockdevUsbDevice::urbs_submitted() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->submitted;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream o;
  o << in.rdbuf();
  return o.str();
}

}  // namespace ramanbench::usbtest
