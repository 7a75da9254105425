// The subcommands of `ramanbench`. Each add_*_command registers its CLI11 subcommand and,
// when the user picks it, stores the function that runs it into `run`.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments {
class TraceSink;
}

namespace ramanbench::cli {

// Returns the process exit code: 0 success, 1 a failure the message explains.
using CommandRun = std::function<int()>;

void add_convert_command(CLI::App& root, CommandRun& run);
void add_demo_command(CLI::App& root, CommandRun& run);
void add_process_command(CLI::App& root, CommandRun& run);
void add_ins_command(CLI::App& root, CommandRun& run);
void add_simulate_ai_command(CLI::App& root, CommandRun& run);
void add_calibrate_command(CLI::App& root, CommandRun& run);
void add_orientation_command(CLI::App& root, CommandRun& run);
void add_gui_command(CLI::App& root, CommandRun& run);
void add_laser_command(CLI::App& root, CommandRun& run);
void add_sim_command(CLI::App& root, CommandRun& run);
void add_spectrometer_command(CLI::App& root, CommandRun& run);
void add_devices_command(CLI::App& root, CommandRun& run);
void add_power_meter_command(CLI::App& root, CommandRun& run);
void add_acquire_command(CLI::App& root, CommandRun& run);
void add_calibrate_camera_command(CLI::App& root, CommandRun& run);

// Prints "ramanbench COMMAND: error: MESSAGE" on stderr and returns 1.
int report_error(std::string_view command, std::string_view message);

// --usb-trace FILE of the device commands: the sink every transfer goes to (none when empty).
Result<std::shared_ptr<instruments::TraceSink>> open_usb_trace(const std::string& path);

// Number validators with one short message ("--for: must be > 0, not '0'"), in place of CLI11's,
// whose messages print the whole double range.
extern const CLI::Validator k_positive;
extern const CLI::Validator k_non_negative;
// Adds a finiteness check to every floating-point option of `app` and of all its subcommands:
// NaN and infinity are never a value (`--for nan` used to mean "no end").
void require_finite_numbers(CLI::App& app);

// A gyro's errors as "ARW:WALK" (angle random walk rad/sqrt(s), bias walk rad/s/sqrt(s), each
// in [0, 1]); the error names the option and the text.
struct GyroErrors {
  double arw_rad_per_sqrt_s = 0, bias_walk_rad_s_per_sqrt_s = 0;
};
Result<GyroErrors> parse_gyro_errors(const std::string& text, std::string_view option);

}  // namespace ramanbench::cli
