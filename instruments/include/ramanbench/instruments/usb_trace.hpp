// USB and HID transfer traces (docs/protocols.md, "Traces"): one text line per transfer, written
// by `--usb-trace FILE` while a real device (or a simulator) talks, and read back to replay a
// conversation against the driver (it must send exactly those bytes and decode those replies)
// or against a simulator (it must answer those bytes). tests/data/protocol holds traces
// transcribed from the vendors' reference code.
//
//   # ramanbench usb-trace 1
//   T_US KIND FIELDS len=N data=BYTES STATUS
//   ctrl_out / ctrl_in:   bmRequestType bRequest wValue wIndex (hex)   len = wLength
//   bulk_out / bulk_in:   endpoint (hex)                               len = bytes sent / asked for
//   hid_write / hid_read: no fields                                    len = bytes written / asked for
//   BYTES: chunks joined by '+', each hex pairs ("0511") or one byte repeated ("00*13"); ".."
//   stands for any byte ("..*4096" for pixel data). STATUS: ok, or the error (timeout, stall,
//   no_device, io, overflow, access, not_found, invalid).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/instruments/hid_transport.hpp"
#include "ramanbench/instruments/usb_transport.hpp"

namespace ramanbench::instruments {

enum class TraceKind { ctrl_out, ctrl_in, bulk_out, bulk_in, hid_write, hid_read };
std::string_view to_string(TraceKind kind);

// Bytes with wildcards: mask[i] false means "any byte here".
struct TraceBytes {
  std::vector<std::uint8_t> bytes;
  std::vector<bool> known;
  [[nodiscard]] bool matches(std::span<const std::uint8_t> actual) const;
  static TraceBytes exact(std::span<const std::uint8_t> data);
};

struct TraceRecord {
  double t_us = 0;
  TraceKind kind = TraceKind::bulk_out;
  ControlSetup setup;         // ctrl_*
  std::uint8_t endpoint = 0;  // bulk_*
  std::size_t length = 0;     // wLength / bytes sent / buffer asked for
  TraceBytes data;            // what went out, or what came back
  std::string status = "ok";
  int line = 0;  // in the file it was read from
};

std::string format_trace_bytes(const TraceBytes& b);
Result<TraceBytes> parse_trace_bytes(std::string_view text);
std::string format_trace_record(const TraceRecord& r);
// A whole trace file; errors name the source and line.
Result<std::vector<TraceRecord>> parse_trace(std::string_view text, std::string_view source);
Result<std::vector<TraceRecord>> read_trace_file(const std::string& path);

// Where a tracing transport writes: a file, flushed line by line, times from its creation.
class TraceSink {
 public:
  static Result<std::shared_ptr<TraceSink>> open_file(const std::string& path);
  void write(TraceRecord r);
  ~TraceSink();
  TraceSink(const TraceSink&) = delete;
  TraceSink& operator=(const TraceSink&) = delete;

 private:
  TraceSink(std::FILE* file, std::string path);
  std::mutex mutex_;
  std::FILE* file_;
  std::string path_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Transports that pass every transfer on and write it to the sink.
std::unique_ptr<UsbTransport> make_tracing_transport(std::unique_ptr<UsbTransport> inner,
                                                     std::shared_ptr<TraceSink> sink);
UsbOpener tracing_opener(UsbOpener inner, std::shared_ptr<TraceSink> sink);
std::unique_ptr<HidTransport> make_tracing_hid_transport(std::unique_ptr<HidTransport> inner,
                                                         std::shared_ptr<TraceSink> sink);
HidOpener tracing_hid_opener(HidOpener inner, std::shared_ptr<TraceSink> sink);

// The conversation a driver must hold, record by record: each transfer it makes is checked
// against the next record (kind, setup or endpoint, wLength, the bytes it sends) and answered
// with the recorded reply and status. The first difference is kept and every later transfer
// fails; `mismatch()` names the record's line and what differed.
class ReplayState {
 public:
  explicit ReplayState(std::vector<TraceRecord> records, std::string source);
  [[nodiscard]] std::optional<std::string> mismatch() const;
  [[nodiscard]] std::size_t consumed() const;
  [[nodiscard]] std::size_t size() const { return records_.size(); }
  // Internal to the replay transports.
  Result<const TraceRecord*> next(TraceKind kind, const ControlSetup* setup, std::uint8_t endpoint, std::size_t length,
                                  std::span<const std::uint8_t> out);

 private:
  mutable std::mutex mutex_;
  std::vector<TraceRecord> records_;
  std::string source_;
  std::size_t at_ = 0;
  std::optional<std::string> mismatch_;
};

std::unique_ptr<UsbTransport> make_replay_transport(std::shared_ptr<ReplayState> state,
                                                    UsbDeviceDescription description);
UsbOpener replay_opener(std::shared_ptr<ReplayState> state, UsbDeviceDescription description);
std::unique_ptr<HidTransport> make_replay_hid_transport(std::shared_ptr<ReplayState> state, HidDeviceInfo description);
HidOpener replay_hid_opener(std::shared_ptr<ReplayState> state, HidDeviceInfo description);

}  // namespace ramanbench::instruments
