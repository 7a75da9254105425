// The Modbus laser driver's transactions and its failure policy (docs/protocols.md, "Modbus failure policy").
#include <fmt/core.h>

#include <cmath>

#include "ramanbench/instruments/modbus_laser.hpp"

namespace ramanbench::instruments {

Error ModbusLaser::make_error(const ModbusError& e, const std::string& where) const {
  const Errc code = e.failure == ModbusFailure::timeout ? Errc::timeout : Errc::device;
  std::string msg = fmt::format("{}: {}: {}", options_.name, where, to_string(e.failure));
  if (!e.detail.empty() && e.detail != to_string(e.failure)) msg += fmt::format(" ({})", e.detail);
  if (link_lost_) msg += "; link lost, laser state unknown";
  return Error{code, msg};
}

void ModbusLaser::apply_failure_policy(const ModbusError& e) {
  last_failure_ = e.failure;
  if (is_exception(e.failure)) {  // a reply arrived: the link is fine, the command was refused
    consecutive_timeouts_ = 0;
    return;
  }
  const bool tcp = client_->transport() == ModbusTransport::tcp;
  if (e.failure == ModbusFailure::timeout) {
    if (++consecutive_timeouts_ >= options_.max_consecutive_timeouts) {
      link_lost_ = true;
    } else if (tcp) {
      need_reopen_ = true;  // a late reply would leave the stream one transaction off
    } else {
      // RTU has no transaction id: let a late reply arrive, then discard it.
      clock_.sleep_for(options_.rtu_flush_wait);
      client_->flush();
    }
  } else if (e.failure == ModbusFailure::bad_data) {
    if (tcp) {
      need_reopen_ = true;
    } else {
      clock_.sleep_for(options_.rtu_flush_wait);
      client_->flush();
    }
  } else {
    link_lost_ = true;
  }
  if (link_lost_) {
    client_->close();
    next_attempt_ = clock_.now();  // the first reconnect is immediate; later ones back off
  }
}

Result<void> ModbusLaser::reopen(bool counted_as_reconnect) {
  client_->close();
  if (auto c = client_->connect(); !c) {
    link_lost_ = true;
    const auto wait = options_.reconnect_backoff[std::min(backoff_index_, options_.reconnect_backoff.size() - 1)];
    backoff_index_++;
    next_attempt_ = clock_.now() + wait;
    return tl::unexpected(make_error(c.error(), fmt::format("reconnect (next attempt in {} ms)", wait.count())));
  }
  if (counted_as_reconnect) reconnects_++;
  need_reopen_ = false;
  return after_reconnect();
}

// After any reconnect the first transaction is a state read; an emitting laser that no run
// owns is switched off (emission never restarts by itself either).
Result<void> ModbusLaser::after_reconnect() {
  in_recovery_ = true;
  const bool was_lost = link_lost_;
  link_lost_ = false;  // consecutive timeouts count across reconnects: a hung server is lost after 3
  Result<void> result{};
  const SignalMap* state = profile_.find("state");
  auto st = read_signal(*state);
  if (!st) {
    result = tl::unexpected(st.error());
  } else {
    const auto it = state->states.find(static_cast<int>(std::lround(*st)));
    const bool on =
        it != state->states.end() && (it->second == LaserState::warmup || it->second == LaserState::emitting);
    if (on && !owned_ && !enabling_ && !options_.observe_only) result = write_emission(false);
  }
  if (!result && link_lost_) {
    in_recovery_ = false;
    return result;
  }
  if (was_lost) backoff_index_ = 0;
  in_recovery_ = false;
  return result;
}

Result<void> ModbusLaser::ensure_link() {
  if (!connected_) return fail(Errc::device, fmt::format("{}: not connected", options_.name));
  if (in_recovery_) return {};
  if (link_lost_) {
    const auto now = clock_.now();
    if (now < next_attempt_) {
      const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(next_attempt_ - now).count();
      return fail(Errc::device, fmt::format("{}: link lost, laser state unknown; next reconnect attempt in {} ms",
                                            options_.name, ms));
    }
    return reopen(true);
  }
  if (need_reopen_) return reopen(true);
  return {};
}

template <class T>
Result<T> ModbusLaser::transact(const std::string& where, const std::function<ModbusResult<T>()>& call) {
  if (auto l = ensure_link(); !l) return tl::unexpected(l.error());
  auto r = call();
  if (r) {
    consecutive_timeouts_ = 0;
    last_failure_.reset();
    if constexpr (std::is_void_v<T>) {
      return {};
    } else {
      return std::move(*r);
    }
  }
  apply_failure_policy(r.error());
  return tl::unexpected(make_error(r.error(), where));
}

Result<std::vector<std::uint16_t>> ModbusLaser::read_words(RegisterKind kind, int addr, int count,
                                                           const std::string& where) {
  if (kind == RegisterKind::coil || kind == RegisterKind::discrete_input) {
    auto bits = transact<std::vector<bool>>(where, [&] { return client_->read_coils(addr, count); });
    if (!bits) return tl::unexpected(bits.error());
    return std::vector<std::uint16_t>(bits->begin(), bits->end());
  }
  if (kind == RegisterKind::holding)
    return transact<std::vector<std::uint16_t>>(where, [&] { return client_->read_holding(addr, count); });
  return transact<std::vector<std::uint16_t>>(where, [&] { return client_->read_input(addr, count); });
}

Result<double> ModbusLaser::read_signal(const SignalMap& s) {
  auto w = read_words(s.kind, s.addr, s.words(), s.where());
  if (!w) return tl::unexpected(w.error());
  if (s.bit) return static_cast<double>(((*w)[0] >> *s.bit) & 1u);
  if (s.equals) return (*w)[0] == *s.equals ? 1.0 : 0.0;
  return decode_signal(s, w->data());
}

// A write whose reply timed out has unknown effect: re-read before deciding (docs/protocols.md, "Modbus failure policy").
Result<void> ModbusLaser::write_signal(const SignalMap& s, double value) {
  if (options_.observe_only)
    return fail(Errc::safety, fmt::format("{}: {}: observe-only connection does not write", options_.name, s.where()));
  auto words = encode_signal(s, value);
  if (!words)
    return tl::unexpected(Error{words.error().code, fmt::format("{}: {}", options_.name, words.error().message)});
  Result<void> w;
  if (s.kind == RegisterKind::coil) {
    w = transact<void>(s.where(), [&] { return client_->write_coil(s.addr, (*words)[0] != 0); });
  } else if (s.fc == 6) {
    w = transact<void>(s.where(), [&] { return client_->write_register(s.addr, (*words)[0]); });
  } else {
    w = transact<void>(s.where(), [&] { return client_->write_registers(s.addr, *words); });
  }
  if (w || last_failure_ != ModbusFailure::timeout || s.name == "clear_fault") return w;
  auto back = read_signal(s);
  if (back && std::fabs(*back - value) <= s.scale * 0.5) return {};
  const std::string seen = back ? fmt::format("re-read shows {}", *back) : "re-read failed too";
  return fail(Errc::timeout, fmt::format("{}; write of {} has unknown effect, {}", w.error().message, value, seen));
}

}  // namespace ramanbench::instruments
