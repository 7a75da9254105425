// Operator settings that persist between runs of `ramanbench gui` (edit fields, display
// unit, series shown, processing, file paths), as JSON in $XDG_CONFIG_HOME/ramanbench/
// gui.json (default ~/.config/ramanbench/gui.json). Laser setpoints are restored into the
// fields only; nothing is sent to a laser at start-up.
#pragma once

#include <filesystem>

#include "ramanbench/gui/operator_ui.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::platform {

std::filesystem::path default_settings_path();

// A missing file is not an error (first run): the state keeps its defaults.
Result<void> load_settings(const std::filesystem::path& path, gui::UiState& state);
Result<void> save_settings(const std::filesystem::path& path, const gui::UiState& state);

}  // namespace ramanbench::platform
