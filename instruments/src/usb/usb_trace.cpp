// USB/HID trace lines: formatting, parsing, the tracing and the replay transports
// (usb_trace.hpp gives the format).
#include "ramanbench/instruments/usb_trace.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <sstream>

#include "ramanbench/base/atomic_file.hpp"

namespace ramanbench::instruments {
namespace {

constexpr std::string_view k_header = "# ramanbench usb-trace 1";

std::string hex2(std::uint8_t v) {
  static const char* d = "0123456789abcdef";
  return {d[v >> 4], d[v & 0xF]};
}

std::string hex4(std::uint16_t v) {
  return hex2(static_cast<std::uint8_t>(v >> 8)) + hex2(static_cast<std::uint8_t>(v & 0xFF));
}

std::optional<unsigned> parse_hex(std::string_view t, unsigned max) {
  unsigned v = 0;
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v, 16);
  if (t.empty() || ec != std::errc{} || p != t.data() + t.size() || v > max) return std::nullopt;
  return v;
}

std::string status_of(const UsbError& e) { return std::string(to_string(e.code)); }
std::string status_of(const HidError& e) { return std::string(to_string(e.code)); }

std::optional<UsbErrc> usb_errc(std::string_view s) {
  for (auto c : {UsbErrc::timeout, UsbErrc::stall, UsbErrc::no_device, UsbErrc::io, UsbErrc::overflow, UsbErrc::access,
                 UsbErrc::not_found, UsbErrc::invalid})
    if (to_string(c) == s) return c;
  return std::nullopt;
}
std::optional<HidErrc> hid_errc(std::string_view s) {
  for (auto c :
       {HidErrc::timeout, HidErrc::no_device, HidErrc::io, HidErrc::access, HidErrc::not_found, HidErrc::invalid})
    if (to_string(c) == s) return c;
  return std::nullopt;
}

bool is_control(TraceKind k) { return k == TraceKind::ctrl_out || k == TraceKind::ctrl_in; }
bool is_bulk(TraceKind k) { return k == TraceKind::bulk_out || k == TraceKind::bulk_in; }

}  // namespace

std::string_view to_string(TraceKind kind) {
  switch (kind) {
    case TraceKind::ctrl_out: return "ctrl_out";
    case TraceKind::ctrl_in: return "ctrl_in";
    case TraceKind::bulk_out: return "bulk_out";
    case TraceKind::bulk_in: return "bulk_in";
    case TraceKind::hid_write: return "hid_write";
    case TraceKind::hid_read: return "hid_read";
  }
  return "?";
}

bool TraceBytes::matches(std::span<const std::uint8_t> actual) const {
  if (actual.size() != bytes.size()) return false;
  for (std::size_t i = 0; i < bytes.size(); ++i)
    if (known[i] && bytes[i] != actual[i]) return false;
  return true;
}

TraceBytes TraceBytes::exact(std::span<const std::uint8_t> data) {
  return {std::vector<std::uint8_t>(data.begin(), data.end()), std::vector<bool>(data.size(), true)};
}

std::string format_trace_bytes(const TraceBytes& b) {
  // Runs of 8 or more equal bytes (or wildcards) as XX*N, the rest as hex pairs.
  std::string out;
  std::string literal;
  auto flush = [&] {
    if (literal.empty()) return;
    if (!out.empty()) out += '+';
    out += literal;
    literal.clear();
  };
  std::size_t i = 0;
  while (i < b.bytes.size()) {
    std::size_t j = i + 1;
    while (j < b.bytes.size() && b.known[j] == b.known[i] && (!b.known[i] || b.bytes[j] == b.bytes[i])) ++j;
    const std::string one = b.known[i] ? hex2(b.bytes[i]) : "..";
    if (j - i >= 8) {
      flush();
      if (!out.empty()) out += '+';
      out += one + "*" + std::to_string(j - i);
    } else {
      for (std::size_t k = i; k < j; ++k) literal += one;
    }
    i = j;
  }
  flush();
  return out;
}

Result<TraceBytes> parse_trace_bytes(std::string_view text) {
  TraceBytes b;
  if (text.empty()) return b;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto plus = text.find('+', start);
    const auto chunk = text.substr(start, plus == std::string_view::npos ? std::string_view::npos : plus - start);
    const auto star = chunk.find('*');
    if (star != std::string_view::npos) {
      const auto byte = chunk.substr(0, star);
      std::size_t n = 0;
      const auto count = chunk.substr(star + 1);
      auto [p, ec] = std::from_chars(count.data(), count.data() + count.size(), n);
      if (ec != std::errc{} || p != count.data() + count.size() || n == 0 || n > (1u << 24))
        return fail(Errc::parse_error, "'" + std::string(chunk) + "': a repeat is XX*N with N >= 1");
      if (byte == "..") {
        b.bytes.insert(b.bytes.end(), n, 0);
        b.known.insert(b.known.end(), n, false);
      } else {
        auto v = parse_hex(byte, 0xFF);
        if (!v || byte.size() != 2)
          return fail(Errc::parse_error, "'" + std::string(chunk) + "': not a byte to repeat");
        b.bytes.insert(b.bytes.end(), n, static_cast<std::uint8_t>(*v));
        b.known.insert(b.known.end(), n, true);
      }
    } else {
      if (chunk.size() % 2 != 0)
        return fail(Errc::parse_error, "'" + std::string(chunk) + "': an odd number of hex digits");
      for (std::size_t i = 0; i < chunk.size(); i += 2) {
        const auto pair = chunk.substr(i, 2);
        if (pair == "..") {
          b.bytes.push_back(0);
          b.known.push_back(false);
          continue;
        }
        auto v = parse_hex(pair, 0xFF);
        if (!v) return fail(Errc::parse_error, "'" + std::string(pair) + "' is not a hex byte");
        b.bytes.push_back(static_cast<std::uint8_t>(*v));
        b.known.push_back(true);
      }
    }
    if (plus == std::string_view::npos) break;
    start = plus + 1;
  }
  return b;
}

std::string format_trace_record(const TraceRecord& r) {
  char t[32];
  std::snprintf(t, sizeof t, "%.1f", r.t_us);
  std::string line = std::string(t) + " " + std::string(to_string(r.kind));
  if (is_control(r.kind))
    line += " " + hex2(r.setup.request_type) + " " + hex2(r.setup.request) + " " + hex4(r.setup.value) + " " +
            hex4(r.setup.index);
  if (is_bulk(r.kind)) line += " " + hex2(r.endpoint);
  line += " len=" + std::to_string(r.length) + " data=" + format_trace_bytes(r.data) + " " + r.status;
  return line;
}

Result<std::vector<TraceRecord>> parse_trace(std::string_view text, std::string_view source) {
  std::vector<TraceRecord> out;
  std::istringstream in{std::string(text)};
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    auto bad = [&](const std::string& what) {
      return fail(Errc::parse_error, std::string(source) + ":" + std::to_string(n) + ": " + what);
    };
    std::istringstream f(line);
    std::vector<std::string> w;
    for (std::string x; f >> x;) w.push_back(x);
    TraceRecord r;
    r.line = n;
    std::size_t i = 0;
    char* end = nullptr;
    r.t_us = std::strtod(w[i].c_str(), &end);
    if (*end != '\0') return bad("'" + w[i] + "' is not a time in us");
    if (++i >= w.size()) return bad("no transfer kind");
    const std::string& kind = w[i++];
    bool known = false;
    for (auto k : {TraceKind::ctrl_out, TraceKind::ctrl_in, TraceKind::bulk_out, TraceKind::bulk_in,
                   TraceKind::hid_write, TraceKind::hid_read})
      if (to_string(k) == kind) {
        r.kind = k;
        known = true;
      }
    if (!known)
      return bad("'" + kind + "' is not a transfer kind (ctrl_out, ctrl_in, bulk_out, bulk_in, hid_write, hid_read)");
    const std::size_t fields = is_control(r.kind) ? 4 : is_bulk(r.kind) ? 1 : 0;
    if (w.size() != i + fields + 3)
      return bad("expected " + std::to_string(fields) + " fields, len=, data= and a status");
    if (is_control(r.kind)) {
      auto rt = parse_hex(w[i], 0xFF), rq = parse_hex(w[i + 1], 0xFF), v = parse_hex(w[i + 2], 0xFFFF),
           ix = parse_hex(w[i + 3], 0xFFFF);
      if (!rt || !rq || !v || !ix) return bad("bmRequestType bRequest wValue wIndex must be hex");
      r.setup = {static_cast<std::uint8_t>(*rt), static_cast<std::uint8_t>(*rq), static_cast<std::uint16_t>(*v),
                 static_cast<std::uint16_t>(*ix)};
    } else if (is_bulk(r.kind)) {
      auto ep = parse_hex(w[i], 0xFF);
      if (!ep) return bad("'" + w[i] + "' is not an endpoint");
      r.endpoint = static_cast<std::uint8_t>(*ep);
    }
    i += fields;
    if (w[i].rfind("len=", 0) != 0) return bad("'" + w[i] + "': expected len=N");
    r.length = std::strtoull(w[i].c_str() + 4, &end, 10);
    if (*end != '\0') return bad("'" + w[i] + "': len is not a number");
    ++i;
    if (w[i].rfind("data=", 0) != 0) return bad("'" + w[i] + "': expected data=BYTES");
    auto data = parse_trace_bytes(std::string_view(w[i]).substr(5));
    if (!data) return bad(data.error().message);
    r.data = std::move(*data);
    r.status = w[i + 1];
    if (r.status != "ok" && !usb_errc(r.status) && !hid_errc(r.status))
      return bad("'" + r.status + "' is not a status");
    out.push_back(std::move(r));
  }
  return out;
}

Result<std::vector<TraceRecord>> read_trace_file(const std::string& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  return parse_trace(*text, path);
}

// ---- sink --------------------------------------------------------------------------------

TraceSink::TraceSink(std::FILE* file, std::string path) : file_(file), path_(std::move(path)) {}

TraceSink::~TraceSink() {
  if (file_ != nullptr) std::fclose(file_);
}

Result<std::shared_ptr<TraceSink>> TraceSink::open_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return fail(Errc::io_error, path + ": cannot write the trace");
  std::fprintf(f, "%s\n# t_us kind fields len=N data=BYTES status\n", std::string(k_header).c_str());
  std::fflush(f);
  return std::shared_ptr<TraceSink>(new TraceSink(f, path));
}

void TraceSink::write(TraceRecord r) {
  std::lock_guard lock(mutex_);
  r.t_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(file_, "%s\n", format_trace_record(r).c_str());
  std::fflush(file_);
}

// ---- tracing transports ------------------------------------------------------------------

namespace {

class TracingTransport final : public UsbTransport {
 public:
  TracingTransport(std::unique_ptr<UsbTransport> inner, std::shared_ptr<TraceSink> sink)
      : inner_(std::move(inner)), sink_(std::move(sink)) {}
  UsbResult<std::size_t> control_out(const ControlSetup& s, std::span<const std::uint8_t> data, UsbTimeout t) override {
    auto r = inner_->control_out(s, data, t);
    log(TraceKind::ctrl_out, s, 0, data.size(), data, r);
    return r;
  }
  UsbResult<std::size_t> control_in(const ControlSetup& s, std::span<std::uint8_t> buf, UsbTimeout t) override {
    auto r = inner_->control_in(s, buf, t);
    log(TraceKind::ctrl_in, s, 0, buf.size(), r ? buf.first(*r) : buf.first(0), r);
    return r;
  }
  UsbResult<std::size_t> bulk_out(std::uint8_t ep, std::span<const std::uint8_t> data, UsbTimeout t) override {
    auto r = inner_->bulk_out(ep, data, t);
    log(TraceKind::bulk_out, {}, ep, data.size(), data, r);
    return r;
  }
  UsbResult<std::size_t> bulk_in(std::uint8_t ep, std::span<std::uint8_t> buf, UsbTimeout t) override {
    auto r = inner_->bulk_in(ep, buf, t);
    log(TraceKind::bulk_in, {}, ep, buf.size(), r ? buf.first(*r) : buf.first(0), r);
    return r;
  }
  [[nodiscard]] const UsbDeviceDescription& description() const override { return inner_->description(); }

 private:
  void log(TraceKind k, const ControlSetup& s, std::uint8_t ep, std::size_t len, std::span<const std::uint8_t> bytes,
           const UsbResult<std::size_t>& r) {
    TraceRecord rec;
    rec.kind = k;
    rec.setup = s;
    rec.endpoint = ep;
    rec.length = len;
    rec.data = TraceBytes::exact(bytes);
    rec.status = r ? "ok" : status_of(r.error());
    sink_->write(std::move(rec));
  }
  std::unique_ptr<UsbTransport> inner_;
  std::shared_ptr<TraceSink> sink_;
};

class TracingHidTransport final : public HidTransport {
 public:
  TracingHidTransport(std::unique_ptr<HidTransport> inner, std::shared_ptr<TraceSink> sink)
      : inner_(std::move(inner)), sink_(std::move(sink)) {}
  HidResult<std::size_t> write(std::span<const std::uint8_t> data) override {
    auto r = inner_->write(data);
    log(TraceKind::hid_write, data.size(), data, r);
    return r;
  }
  HidResult<std::size_t> read(std::span<std::uint8_t> buf, HidTimeout t) override {
    auto r = inner_->read(buf, t);
    log(TraceKind::hid_read, buf.size(), r ? buf.first(*r) : buf.first(0), r);
    return r;
  }
  [[nodiscard]] const HidDeviceInfo& description() const override { return inner_->description(); }

 private:
  void log(TraceKind k, std::size_t len, std::span<const std::uint8_t> bytes, const HidResult<std::size_t>& r) {
    TraceRecord rec;
    rec.kind = k;
    rec.length = len;
    rec.data = TraceBytes::exact(bytes);
    rec.status = r ? "ok" : status_of(r.error());
    sink_->write(std::move(rec));
  }
  std::unique_ptr<HidTransport> inner_;
  std::shared_ptr<TraceSink> sink_;
};

}  // namespace

std::unique_ptr<UsbTransport> make_tracing_transport(std::unique_ptr<UsbTransport> inner,
                                                     std::shared_ptr<TraceSink> sink) {
  return std::make_unique<TracingTransport>(std::move(inner), std::move(sink));
}

UsbOpener tracing_opener(UsbOpener inner, std::shared_ptr<TraceSink> sink) {
  return [inner = std::move(inner), sink = std::move(sink)]() -> UsbResult<std::unique_ptr<UsbTransport>> {
    auto t = inner();
    if (!t) return t;
    return make_tracing_transport(std::move(*t), sink);
  };
}

std::unique_ptr<HidTransport> make_tracing_hid_transport(std::unique_ptr<HidTransport> inner,
                                                         std::shared_ptr<TraceSink> sink) {
  return std::make_unique<TracingHidTransport>(std::move(inner), std::move(sink));
}

HidOpener tracing_hid_opener(HidOpener inner, std::shared_ptr<TraceSink> sink) {
  return [inner = std::move(inner), sink = std::move(sink)]() -> HidResult<std::unique_ptr<HidTransport>> {
    auto t = inner();
    if (!t) return t;
    return make_tracing_hid_transport(std::move(*t), sink);
  };
}

// ---- replay ------------------------------------------------------------------------------

ReplayState::ReplayState(std::vector<TraceRecord> records, std::string source)
    : records_(std::move(records)), source_(std::move(source)) {}

std::optional<std::string> ReplayState::mismatch() const {
  std::lock_guard lock(mutex_);
  return mismatch_;
}

std::size_t ReplayState::consumed() const {
  std::lock_guard lock(mutex_);
  return at_;
}

Result<const TraceRecord*> ReplayState::next(TraceKind kind, const ControlSetup* setup, std::uint8_t endpoint,
                                             std::size_t length, std::span<const std::uint8_t> out) {
  std::lock_guard lock(mutex_);
  auto differ = [&](const std::string& what) -> Result<const TraceRecord*> {
    if (!mismatch_) mismatch_ = what;
    return fail(Errc::device, *mismatch_);
  };
  if (mismatch_) return fail(Errc::device, *mismatch_);
  std::string got = std::string(to_string(kind));
  if (setup)
    got += " " + hex2(setup->request_type) + " " + hex2(setup->request) + " " + hex4(setup->value) + " " +
           hex4(setup->index);
  if (kind == TraceKind::bulk_out || kind == TraceKind::bulk_in) got += " " + hex2(endpoint);
  if (at_ >= records_.size()) return differ(source_ + ": the trace has ended, the driver sent " + got);
  const TraceRecord& r = records_[at_];
  const std::string where = source_ + ":" + std::to_string(r.line) + ": ";
  if (r.kind != kind) return differ(where + "expected " + std::string(to_string(r.kind)) + ", the driver made " + got);
  if (setup && (r.setup.request_type != setup->request_type || r.setup.request != setup->request ||
                r.setup.value != setup->value || r.setup.index != setup->index))
    return differ(where + "expected " + format_trace_record(r) + ", the driver sent " + got);
  if ((kind == TraceKind::bulk_out || kind == TraceKind::bulk_in) && r.endpoint != endpoint)
    return differ(where + "expected endpoint " + hex2(r.endpoint) + ", the driver used " + hex2(endpoint));
  if (kind == TraceKind::ctrl_in && r.length != length)
    return differ(where + "expected wLength " + std::to_string(r.length) + ", the driver asked for " +
                  std::to_string(length));
  if ((kind == TraceKind::ctrl_out || kind == TraceKind::bulk_out || kind == TraceKind::hid_write) &&
      !r.data.matches(out))
    return differ(where + "the driver sent data=" + format_trace_bytes(TraceBytes::exact(out)) +
                  ", the trace has data=" + format_trace_bytes(r.data));
  ++at_;
  return &r;
}

namespace {

class ReplayTransport final : public UsbTransport {
 public:
  ReplayTransport(std::shared_ptr<ReplayState> s, UsbDeviceDescription d)
      : state_(std::move(s)), description_(std::move(d)) {}
  UsbResult<std::size_t> control_out(const ControlSetup& s, std::span<const std::uint8_t> data, UsbTimeout) override {
    auto r = state_->next(TraceKind::ctrl_out, &s, 0, data.size(), data);
    if (!r) return usb_fail(UsbErrc::invalid, r.error().message);
    return answer(**r, data.size());
  }
  UsbResult<std::size_t> control_in(const ControlSetup& s, std::span<std::uint8_t> buf, UsbTimeout) override {
    auto r = state_->next(TraceKind::ctrl_in, &s, 0, buf.size(), {});
    if (!r) return usb_fail(UsbErrc::invalid, r.error().message);
    return copy(**r, buf);
  }
  UsbResult<std::size_t> bulk_out(std::uint8_t ep, std::span<const std::uint8_t> data, UsbTimeout) override {
    auto r = state_->next(TraceKind::bulk_out, nullptr, ep, data.size(), data);
    if (!r) return usb_fail(UsbErrc::invalid, r.error().message);
    return answer(**r, data.size());
  }
  UsbResult<std::size_t> bulk_in(std::uint8_t ep, std::span<std::uint8_t> buf, UsbTimeout) override {
    auto r = state_->next(TraceKind::bulk_in, nullptr, ep, buf.size(), {});
    if (!r) return usb_fail(UsbErrc::invalid, r.error().message);
    return copy(**r, buf);
  }
  [[nodiscard]] const UsbDeviceDescription& description() const override { return description_; }

 private:
  static UsbResult<std::size_t> answer(const TraceRecord& r, std::size_t n) {
    if (r.status == "ok") return n;
    return usb_fail(usb_errc(r.status).value_or(UsbErrc::io), "replayed " + r.status);
  }
  static UsbResult<std::size_t> copy(const TraceRecord& r, std::span<std::uint8_t> buf) {
    if (r.status != "ok") return usb_fail(usb_errc(r.status).value_or(UsbErrc::io), "replayed " + r.status);
    if (r.data.bytes.size() > buf.size())
      return usb_fail(UsbErrc::overflow, "replayed reply is larger than the buffer");
    std::copy(r.data.bytes.begin(), r.data.bytes.end(), buf.begin());
    return r.data.bytes.size();
  }
  std::shared_ptr<ReplayState> state_;
  UsbDeviceDescription description_;
};

class ReplayHidTransport final : public HidTransport {
 public:
  ReplayHidTransport(std::shared_ptr<ReplayState> s, HidDeviceInfo d)
      : state_(std::move(s)), description_(std::move(d)) {}
  HidResult<std::size_t> write(std::span<const std::uint8_t> data) override {
    auto r = state_->next(TraceKind::hid_write, nullptr, 0, data.size(), data);
    if (!r) return hid_fail(HidErrc::invalid, r.error().message);
    if ((*r)->status != "ok") return hid_fail(hid_errc((*r)->status).value_or(HidErrc::io), "replayed " + (*r)->status);
    return data.size();
  }
  HidResult<std::size_t> read(std::span<std::uint8_t> buf, HidTimeout) override {
    auto r = state_->next(TraceKind::hid_read, nullptr, 0, buf.size(), {});
    if (!r) return hid_fail(HidErrc::invalid, r.error().message);
    const auto& rec = **r;
    if (rec.status != "ok") return hid_fail(hid_errc(rec.status).value_or(HidErrc::io), "replayed " + rec.status);
    const auto n = std::min(buf.size(), rec.data.bytes.size());
    std::copy_n(rec.data.bytes.begin(), n, buf.begin());
    return n;
  }
  [[nodiscard]] const HidDeviceInfo& description() const override { return description_; }

 private:
  std::shared_ptr<ReplayState> state_;
  HidDeviceInfo description_;
};

}  // namespace

std::unique_ptr<UsbTransport> make_replay_transport(std::shared_ptr<ReplayState> state,
                                                    UsbDeviceDescription description) {
  return std::make_unique<ReplayTransport>(std::move(state), std::move(description));
}

UsbOpener replay_opener(std::shared_ptr<ReplayState> state, UsbDeviceDescription description) {
  return
      [state = std::move(state), description = std::move(description)]() -> UsbResult<std::unique_ptr<UsbTransport>> {
        return make_replay_transport(state, description);
      };
}

std::unique_ptr<HidTransport> make_replay_hid_transport(std::shared_ptr<ReplayState> state, HidDeviceInfo description) {
  return std::make_unique<ReplayHidTransport>(std::move(state), std::move(description));
}

HidOpener replay_hid_opener(std::shared_ptr<ReplayState> state, HidDeviceInfo description) {
  return
      [state = std::move(state), description = std::move(description)]() -> HidResult<std::unique_ptr<HidTransport>> {
        return make_replay_hid_transport(state, description);
      };
}

}  // namespace ramanbench::instruments
