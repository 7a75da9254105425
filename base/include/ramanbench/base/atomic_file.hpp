// Crash-safe file output: content goes to a temporary file in the target's folder, is
// flushed to disk, then renamed over the target. A crash leaves the old file or the new
// one, never half of either. What the writer respects (docs/files.md, "Writing files"):
//  - "-" is standard output;
//  - a target that is not a regular file (a device, a FIFO, a socket) is written through, never
//    renamed over;
//  - a symlink's final target is what gets replaced, atomically, in the target's folder;
//  - a replaced file keeps its mode, and its owner where the process may set it;
//  - temporary names carry the writer's pid (.NAME.tmp-PID-RANDOM), and the next writer of the
//    same target removes the temporaries of writers that are gone.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "ramanbench/base/error.hpp"

namespace ramanbench {

Result<void> write_file_atomic(const std::filesystem::path& path, std::string_view content);

// Writes all of `content` to the open descriptor (retrying short writes and EINTR); the error
// names `path` and the system's reason.
Result<void> write_all(int fd, std::string_view content, const std::filesystem::path& path);

// The temporary a writer of `target` uses, in the target's folder: .NAME.tmp-PID-RANDOM.
std::filesystem::path temp_path_for(const std::filesystem::path& target);
// True for a name temp_path_for makes (any target).
bool is_temp_name(std::string_view name);
// The pid in such a name (0 when it is not one).
long temp_name_pid(std::string_view name);
// Removes the temporaries of `target` left by writers that are no longer running (the folder is
// listed once per process); how many.
std::size_t remove_stale_temps(const std::filesystem::path& target);

// Reads a whole file; the error names the path.
Result<std::string> read_file(const std::filesystem::path& path);

}  // namespace ramanbench
