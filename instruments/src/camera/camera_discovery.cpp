// /dev/video* listing: the card name from sysfs (video4linux/videoN/name) and, when the node
// opens, VIDIOC_QUERYCAP to keep only capture devices (UVC cameras also expose metadata nodes).
#include "ramanbench/instruments/camera_discovery.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

namespace ramanbench::instruments {

std::vector<DiscoveredDevice> discover_cameras(const std::filesystem::path& dev_root,
                                               const std::filesystem::path& sysfs_root) {
  std::vector<std::pair<int, std::filesystem::path>> nodes;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dev_root, ec), end; !ec && it != end; it.increment(ec)) {
    const auto name = it->path().filename().string();
    if (!name.starts_with("video") || name.size() == 5) continue;
    const auto digits = name.substr(5);
    if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    nodes.emplace_back(std::stoi(digits), it->path());
  }
  std::sort(nodes.begin(), nodes.end());
  std::vector<DiscoveredDevice> out;
  for (const auto& [index, path] : nodes) {
    DiscoveredDevice d;
    d.kind = "camera";
    d.uri = "camera://" + path.string();
    std::ifstream name_file(sysfs_root / "class/video4linux" / path.filename() / "name");
    std::getline(name_file, d.name);
    if (d.name.empty()) d.name = "V4L2 device";
    const int fd = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
      d.detail = std::string("cannot open: ") + std::strerror(errno) + " (capture capability unknown)";
      out.push_back(std::move(d));
      continue;
    }
    v4l2_capability cap{};
    const int rc = ::ioctl(fd, VIDIOC_QUERYCAP, &cap);
    const int err = errno;
    ::close(fd);
    if (rc != 0) {
      d.detail = std::string("not a V4L2 device (VIDIOC_QUERYCAP: ") + std::strerror(err) + ")";
      out.push_back(std::move(d));
      continue;
    }
    const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
    if (!(caps & V4L2_CAP_VIDEO_CAPTURE)) continue;  // metadata or output node of the same camera
    d.detail = std::string("driver ") + reinterpret_cast<const char*>(cap.driver) + ", bus " +
               reinterpret_cast<const char*>(cap.bus_info) + "; needs ?calibration=FILE";
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace ramanbench::instruments
