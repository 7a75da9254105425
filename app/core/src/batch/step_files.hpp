// The files of one spectrum, written the batch way: each file to a temporary name and renamed
// into place (a reader or a resume never sees half a file), flushed to disk later together
// with the journal by one syncfs (group commit). write_file_atomic flushes every file and its
// folder — eight flushes a spectrum — which on a busy disk caps a run far below its rate goal.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::core::batch {

class StepFiles {
 public:
  explicit StepFiles(std::filesystem::path dir) : dir_(std::move(dir)) {}
  // Writes DIR/NAME through a temporary file and a rename (no flush yet).
  Result<void> put(const std::string& name, std::string_view content);
  // A file some other writer put in place (e.g. the PNG), recorded for the journal.
  void adopt(const std::string& name) { names_.push_back(name); }
  // Flushes everything written so far on this folder's filesystem to disk.
  Result<void> flush();
  [[nodiscard]] const std::vector<std::string>& names() const { return names_; }

 private:
  std::filesystem::path dir_;
  std::vector<std::string> names_;
};

// Temporary files a killed run may have left (".NAME.tmp-PID-RANDOM", temp_path_for); removed on
// resume.
std::vector<std::filesystem::path> leftover_temp_files(const std::filesystem::path& dir);

}  // namespace ramanbench::core::batch
