// One entry point for every spectrum file format: pick by name or by file content, read,
// and write (atomically).
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>

#include "ramanbench/spectra/spectrum.hpp"
#include "ramanbench/spectra/text_format.hpp"

namespace ramanbench::spectra {

enum class FileFormat { csv, jcamp, json };

std::string_view to_string(FileFormat f);                            // "csv", "jdx", "json"
std::optional<FileFormat> parse_file_format(std::string_view name);  // csv|jdx|jcamp|dx|json
std::string_view file_extension(FileFormat f);                       // ".csv", ".jdx", ".json"

// JCAMP-DX when the text starts with "##TITLE=", JSON when it starts with '{', else text.
FileFormat detect_format(std::string_view head);

// Reads any supported file; for a multi-block JCAMP-DX file, the first block.
Result<Spectrum> read_spectrum(const std::filesystem::path& path, const TextReadOptions& options = {});
Result<Spectrum> parse_spectrum(std::string_view text, std::string_view what, const TextReadOptions& options = {});

Result<void> write_spectrum(const std::filesystem::path& path, const Spectrum& s, FileFormat format);

}  // namespace ramanbench::spectra
