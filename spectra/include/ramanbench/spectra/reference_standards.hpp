// Reference data for x-axis calibration, carried as values: atomic emission lines (nm in
// standard air) for the pixel -> wavelength fit, and Raman-shift standards (cm-1) for checking
// and correcting a shift axis. The data ship in assets/calibration/; the loaders read them.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::spectra {

// One lamp line. Intensities depend on the lamp and the detector; they only weight matching.
struct EmissionLine {
  double wavelength_nm_air = 0;
  double relative_intensity = 1;
  std::string source;
  bool operator==(const EmissionLine&) const = default;
};

struct ReferenceBand {
  double shift_cm1 = 0;
  double relative_intensity = 1;  // ASTM E1840 rank (1 weak .. 4 strong, 5 primary)
  bool primary = false;
  bool operator==(const ReferenceBand&) const = default;
};

struct ReferenceStandard {
  std::string name;                  // canonical key, lower case: "polystyrene", "silicon", ...
  std::vector<std::string> aliases;  // other accepted names ("ps", "tylenol", ...)
  std::string display_name;
  std::string source;
  std::vector<ReferenceBand> bands;  // ascending shift

  // The primary band, or the strongest when none is marked.
  [[nodiscard]] const ReferenceBand& primary_band() const;
  bool operator==(const ReferenceStandard&) const = default;
};

// CSV with the header `wavelength_nm_air,relative_intensity,source` (column order free, extra
// columns ignored). Returns the lines sorted by wavelength. `what` names the input in errors.
Result<std::vector<EmissionLine>> parse_emission_lines(std::string_view csv_text, std::string_view what);
Result<std::vector<EmissionLine>> load_emission_lines(const std::filesystem::path& csv_file);

// JSON {"standards": [{"name", "aliases", "display_name", "source", "bands": [{"shift_cm1",
// "relative_intensity", "primary"}]}]} as in assets/calibration/reference_standards.json.
Result<std::vector<ReferenceStandard>> parse_reference_standards(std::string_view json_text, std::string_view what);
Result<std::vector<ReferenceStandard>> load_reference_standards(const std::filesystem::path& json_file);

// Looks a standard up by name or alias, ignoring case, spaces, '-' and '_'. An unknown name is
// Errc::invalid_argument naming the parameter `standard` and listing the known names.
Result<ReferenceStandard> find_standard(std::span<const ReferenceStandard> standards, std::string_view name);

// The lines inside [min_nm, max_nm] (inclusive), e.g. what a detector window can see.
std::vector<EmissionLine> lines_in_range(std::span<const EmissionLine> lines, double min_nm, double max_nm);

}  // namespace ramanbench::spectra
