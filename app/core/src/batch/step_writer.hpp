// The files of one batch spectrum as the plan's [output] asks for them (docs/files.md): raw
// (dark subtracted when darks were taken) or processed through the plan's pipeline, as CSV,
// JCAMP-DX, JSON and PNG, each renamed into place; the processed peak summary goes into the
// step's summary row.
#pragma once

#include <filesystem>
#include <vector>

#include "ramanbench/core/batch/plan.hpp"
#include "ramanbench/core/batch/summary.hpp"
#include "ramanbench/spectra/spectrum.hpp"

namespace ramanbench::core::batch {

// Writes STEM.* into out_dir and lists them in row.files.
Result<void> write_step(const Plan& plan, const std::filesystem::path& out_dir, const Step& step,
                        spectra::Spectrum& spectrum, const std::vector<double>* dark, SummaryRow& row);

}  // namespace ramanbench::core::batch
