// V4L2 capture devices for `ramanbench devices`: /dev/video* with the card name from sysfs and
// the capture capability from VIDIOC_QUERYCAP (no OpenCV: listing must not open a stream).
#pragma once

#include <filesystem>
#include <vector>

#include "ramanbench/instruments/discovery.hpp"

namespace ramanbench::instruments {

std::vector<DiscoveredDevice> discover_cameras(const std::filesystem::path& dev_root = "/dev",
                                               const std::filesystem::path& sysfs_root = "/sys");

}  // namespace ramanbench::instruments
