// The live processing of the operator GUI: the Processing panel's settings as a spectra
// pipeline (arPLS baseline, find_peaks with an SNR threshold), run on each published frame.
#pragma once

#include "ramanbench/core/ui_model.hpp"
#include "ramanbench/spectra/pipeline.hpp"

namespace ramanbench::core::bench {

// The pipeline the settings stand for (peaks are then kept when their SNR reaches the
// threshold, see process_spectrum).
spectra::PipelineConfig pipeline_config(const ProcessingSettings& settings);

// Runs the pipeline on snapshot.x / snapshot.y and fills baseline, corrected, peaks,
// iterations, convergence and processing_source. An error leaves them empty and is returned.
Result<void> process_spectrum(SpectrumSnapshot& snapshot, const ProcessingSettings& settings);

}  // namespace ramanbench::core::bench
