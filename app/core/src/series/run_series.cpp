// run_series: one spectrometer, one file, every frame through the recorder's ring.
#include "ramanbench/core/series/run_series.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cstdio>
#include <ctime>

#include "ramanbench/version.hpp"
#include "ramanbench/base/units.hpp"

namespace ramanbench::core::series {

namespace {

std::string utc_now_iso8601() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                     tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
}

// Seconds from an ISO 8601 UTC time as written above ("2026-12-14T22:31:05.123Z") to now.
std::optional<double> seconds_since(const std::string& iso) {
  std::tm tm{};
  int ms = 0;
  char dot = 0;
  const int n = std::sscanf(iso.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d%c%3d", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                            &tm.tm_hour, &tm.tm_min, &tm.tm_sec, &dot, &ms);
  if (n < 6) return std::nullopt;
  if (n < 8 || dot != '.') ms = 0;
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  const std::time_t t = timegm(&tm);
  if (t == static_cast<std::time_t>(-1)) return std::nullopt;
  const auto start = std::chrono::system_clock::from_time_t(t) + std::chrono::milliseconds(ms);
  return std::chrono::duration<double>(std::chrono::system_clock::now() - start).count();
}

}  // namespace

Result<SeriesReport> run_series(instruments::Spectrometer& spectrometer, const SeriesOptions& options,
                                std::stop_token stop) {
  if (!options.frames && !options.duration)
    return fail(Errc::invalid_argument, "series: give a number of frames or a duration");
  if (options.frames && *options.frames == 0) return fail(Errc::invalid_argument, "series: frames must be at least 1");
  if (options.duration && options.duration->count() <= 0)
    return fail(Errc::invalid_argument, "series: duration must be positive");
  if (options.out.empty()) return fail(Errc::invalid_argument, "series: no output file");
  SeriesFormat format = SeriesFormat::hdf5;
  if (options.format) {
    format = *options.format;
  } else {
    auto f = series_format_from_path(options.out);
    if (!f) return tl::unexpected(f.error());
    format = *f;
  }
  if (auto r = spectrometer.set_integration(options.integration); !r) return tl::unexpected(r.error());

  const auto& id = spectrometer.identity();
  SeriesMetadata meta;
  meta.instrument = fmt::format("{} {}", id.vendor, id.model);
  meta.serial = id.serial;
  meta.integration_ms = base::to_ms(spectrometer.integration());
  meta.excitation_nm = options.excitation_nm ? options.excitation_nm : spectrometer.excitation_nm();
  meta.power_mw = options.power_mw;
  meta.start_time_utc = utc_now_iso8601();
  meta.software_version = k_software;
  meta.x = spectrometer.wavelengths_nm();
  meta.x_unit = "nm";

  // The file is created before the first exposure, so a folder that cannot take it fails here.
  auto writer = open_series_writer(format, options.out, meta, options.writer);
  if (!writer) return tl::unexpected(writer.error());
  const std::uint64_t first_seq = (*writer)->next_sequence();
  const std::optional<SeriesContinuation> continued = (*writer)->continuation();
  const std::uint64_t already = continued ? continued->frames : 0;
  // A continued file's timestamps go on counting from its own start: the time from its
  // start_time_utc to now, and never less than its last frame's.
  double t_offset_s = 0;
  if (continued) t_offset_s = std::max(continued->last_t_s, seconds_since(continued->start_time_utc).value_or(0.0));
  SeriesRecorder recorder(std::move(*writer), meta.pixel_count(), options.recorder);
  recorder.start();

  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t seq = first_seq;
  std::uint64_t taken = 0;
  std::optional<Error> fault;
  std::string reason;
  while (true) {
    if (stop.stop_requested()) {
      reason = "cancelled";
      break;
    }
    if (options.frames && already + taken >= *options.frames) {
      reason = "frames";
      break;
    }
    if (options.duration && std::chrono::steady_clock::now() - t0 >= *options.duration) {
      reason = "duration";
      break;
    }
    auto frame = spectrometer.acquire(options.acquire, stop);
    if (!frame) {
      if (frame.error().code == Errc::cancelled && stop.stop_requested()) {
        reason = "cancelled";
        break;
      }
      fault = frame.error();
      break;
    }
    const double t_s = t_offset_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    auto pushed = recorder.push(SeriesFrameView{seq, t_s, frame->raw, frame->counts});
    if (!pushed) {
      fault = pushed.error();
      break;
    }
    ++seq;
    ++taken;
    if (options.on_frame) {
      if (auto ok = options.on_frame(); !ok) {
        fault = ok.error();
        break;
      }
    }
  }
  const auto elapsed = std::chrono::steady_clock::now() - t0;
  auto finished = recorder.finish();
  const auto stats = recorder.stats();
  if (!finished) return tl::unexpected(finished.error());  // the writer's error names the file and what it kept
  if (fault)
    return fail(fault->code, fmt::format("{} (series stopped after {} frames; {} keeps {})", fault->message, taken,
                                         options.out.string(), already + finished->frames_written));
  return SeriesReport{options.out, *finished, reason, std::chrono::duration_cast<std::chrono::nanoseconds>(elapsed),
                      continued};
}

}  // namespace ramanbench::core::series
