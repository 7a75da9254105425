// The laser side of DeviceBench: command translation under the arming rules, lease
// forwarding, result logging and the mapped status (laser_control.hpp).
#include "ramanbench/core/bench/laser_control.hpp"

#include <algorithm>
#include <fmt/core.h>

#include "ramanbench/core/bench/laser_status_map.hpp"

namespace ramanbench::core::bench {

using namespace std::chrono_literals;

LaserControl::LaserControl(StatusBoard& board, LaserControlOptions options)
    : board_(board), options_(std::move(options)), worker_(options_.queue_capacity, TakeOrder::safety_first) {
  worker_.start(*this);
}

LaserControl::~LaserControl() { shutdown(); }

LaserLight LaserControl::light() const {
  const auto l = light_.load();
  return l ? *l : LaserLight{};
}

void LaserControl::take_lease_renewal() {
  if (renew_.exchange(false, std::memory_order_relaxed) && poller_) poller_->renew_lease();
}

void LaserControl::handle(UiCommand& c) {
  take_lease_renewal();
  std::visit([this](const auto& v) { on(v); }, c);
}

std::chrono::milliseconds LaserControl::step(std::stop_token) {
  take_lease_renewal();
  const bool changed = !outcomes_.empty();
  const auto wait = poller_ ? poller_->step(changed) : options_.worker.poll_period;
  for (auto& o : outcomes_) {
    if (o.result) {
      board_.log(LogLevel::info, "laser: " + o.what);
    } else {
      if (o.kind == LaserCommandKind::arm) operator_armed_ = false;  // the laser refused to arm
      warn("laser: " + o.what + " failed: " + o.result.error().message);
    }
  }
  outcomes_.clear();
  // At most 20 status publishes a second unless something happened: each copies the board.
  if (const auto now = std::chrono::steady_clock::now(); changed || now - last_publish_ >= 50ms) {
    publish(changed);
    last_publish_ = now;
  }
  return std::min<std::chrono::milliseconds>(wait, options_.worker.poll_period);
}

void LaserControl::publish(bool force) {
  LaserStatus ui;
  if (poller_) {
    const auto snap = poller_->snapshot();
    if (!force && snap->polls == last_polls_) return;
    last_polls_ = snap->polls;
    ui = to_ui_status(*snap, operator_armed_, power_setpoint_mw_, wavelength_setpoint_nm_);
    const auto& st = snap->status;
    light_.publish(std::make_shared<LaserLight>(LaserLight{st.state == instruments::LaserState::emitting,
                                                           st.actual_power_mw.value_or(0.0),
                                                           st.actual_wavelength_nm.value_or(0.0)}));
  } else {
    light_.publish(std::make_shared<LaserLight>());
  }
  ui.uri = uri_;
  const bool have = poller_.has_value();
  board_.update([&](StatusSnapshot& st) {
    const auto connection =
        st.device.laser.connection == Connection::failed && !have ? Connection::failed : ui.connection;
    st.device.laser = ui;
    st.device.laser.connection = connection;
    if (have) st.device.last_contact_s = board_.seconds_since_start();
  });
}

void LaserControl::warn(const std::string& text) {
  board_.update([&](StatusSnapshot& st) {
    st.device.error = text;
    board_.append_log(st, LogLevel::warning, text);
  });
}

void LaserControl::send(LaserCommandKind kind, double value, std::string what) {
  if (!poller_) return warn("laser: " + what + " refused: no laser connected");
  auto r = poller_->execute(kind, value);
  outcomes_.push_back({kind, std::move(what), std::move(r)});
}

void LaserControl::disconnect() {
  if (!poller_) return;
  const auto seen = poller_->shut_down();  // emission off, a status read, disconnect
  poller_.reset();
  outcomes_.clear();
  operator_armed_ = false;
  if (seen)
    board_.log(LogLevel::info, "laser " + uri_ + " disconnected (emission off)");
  else
    board_.log(LogLevel::error, "laser " + uri_ + ": laser state UNKNOWN: the device stopped answering (" +
                                    seen.error().message + "); check the laser");
  uri_.clear();
  publish(true);
}

double LaserControl::clamp_wavelength(double nm, const char* what) {
  if (!poller_) return nm;
  const auto id = poller_->snapshot()->identity;
  if (id.tune_max_nm <= id.tune_min_nm) return nm;
  const double c = std::clamp(nm, id.tune_min_nm, id.tune_max_nm);
  if (c != nm)
    board_.log(LogLevel::warning, fmt::format("{} {:.3f} nm is outside the laser's {:.3f}..{:.3f} nm: {:.3f} nm set",
                                              what, nm, id.tune_min_nm, id.tune_max_nm, c));
  return c;
}

void LaserControl::on(const cmd::Connect& c) {
  disconnect();
  board_.update([&](StatusSnapshot& st) {
    st.device.laser.connection = Connection::connecting;
    st.device.laser.uri = c.uri;
  });
  auto laser = options_.open(c.uri);
  Result<void> started = laser ? Result<void>{} : tl::unexpected(laser.error());
  if (laser) {
    poller_.emplace(std::move(*laser), instruments::SteadyClock::instance(), options_.worker);
    started = poller_->connect();
    if (!started) poller_.reset();
  }
  if (!started) {
    const std::string text = "laser " + c.uri + ": " + started.error().message;
    board_.update([&](StatusSnapshot& st) {
      st.device.laser.connection = Connection::failed;
      st.device.error = text;
      board_.append_log(st, LogLevel::error, text);
    });
    return;
  }
  uri_ = c.uri;
  const auto snap = poller_->snapshot();
  const auto& id = snap->identity;
  wavelength_setpoint_nm_ = snap->status.actual_wavelength_nm.value_or(id.tune_min_nm);
  board_.log(LogLevel::info, fmt::format("laser {} connected: {} (max {:.0f} mW, {:.1f}..{:.1f} nm{})", c.uri, id.model,
                                         id.max_power_mw, id.tune_min_nm, id.tune_max_nm,
                                         id.has_watchdog ? ", device watchdog" : ", no device watchdog"));
  publish(true);
}

void LaserControl::on(const cmd::Stop&) {
  operator_armed_ = false;
  send(LaserCommandKind::disable_emission, 0, "STOP: emission off, disarmed");
}

void LaserControl::on(const cmd::Disarm&) {
  operator_armed_ = false;
  send(LaserCommandKind::disable_emission, 0, "disarmed (emission off)");
}

void LaserControl::on(const cmd::SetEmission& c) {
  if (!c.on) return send(LaserCommandKind::disable_emission, 0, "emission off");
  if (!operator_armed_) return warn("laser: emission refused: not armed by the operator");
  send(LaserCommandKind::enable_emission, 0, "emission on");
}

void LaserControl::on(const cmd::Arm&) {
  operator_armed_ = true;
  send(LaserCommandKind::arm, 0, "armed");
}

void LaserControl::on(const cmd::SetPower& c) {
  power_setpoint_mw_ = c.power_mw;
  send(LaserCommandKind::set_power_mw, c.power_mw, fmt::format("power setpoint {:.1f} mW", c.power_mw));
}

void LaserControl::on(const cmd::SetWavelength& c) {
  wavelength_setpoint_nm_ = clamp_wavelength(c.wavelength_nm, "wavelength");
  send(LaserCommandKind::set_wavelength_nm, wavelength_setpoint_nm_,
       fmt::format("wavelength setpoint {:.3f} nm", wavelength_setpoint_nm_));
}

void LaserControl::on(const cmd::ApplyLambdaOpt& c) {
  wavelength_setpoint_nm_ = clamp_wavelength(c.wavelength_nm, "lambda_opt");
  send(LaserCommandKind::set_wavelength_nm, wavelength_setpoint_nm_,
       fmt::format("lambda_opt applied: wavelength setpoint {:.3f} nm", wavelength_setpoint_nm_));
}

}  // namespace ramanbench::core::bench
