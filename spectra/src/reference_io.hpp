// Private helpers shared by the reference-data loaders (line lists, shift and intensity
// standards): whole-file reads and name normalisation for look-ups.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "ramanbench/base/error.hpp"

namespace ramanbench::spectra::xcal_detail {

// The file's bytes; Errc::not_found / io_error name the path.
Result<std::string> read_text_file(const std::filesystem::path& path);

// Lower case without spaces, '-', '_' so that "Poly-styrene" finds "polystyrene".
std::string normalise_name(std::string_view name);

}  // namespace ramanbench::spectra::xcal_detail
