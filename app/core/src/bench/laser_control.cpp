// The laser side of DeviceBench: command translation under the arming rules, lease
// forwarding, result logging and the mapped status.
#include "ramanbench/core/bench/laser_control.hpp"

#include <algorithm>
#include <deque>
#include <fmt/core.h>

#include "ramanbench/core/bench/laser_status_map.hpp"

namespace ramanbench::core::bench {
namespace {

using namespace std::chrono_literals;

// Non-safety commands wait while this many are in flight, so the worker's bounded queue
// always has room for a safety command.
constexpr std::size_t k_max_in_flight = 8;

struct InFlight {
  LaserCommandKind kind;
  std::string what;
  std::future<Result<void>> done;
};

}  // namespace

struct LaserControl::State {
  std::unique_ptr<LaserWorker> worker;
  std::string uri;
  bool operator_armed = false;
  double power_setpoint_mw = 0;
  double wavelength_setpoint_nm = 0;
  std::deque<InFlight> in_flight;
  std::deque<std::pair<LaserCommandKind, std::string>> safety_retry;  // refused by a full worker queue
  std::uint64_t last_polls = 0;
};

LaserControl::LaserControl(StatusBoard& board, LaserControlOptions options)
    : board_(board),
      options_(std::move(options)),
      queue_(options_.queue_capacity),
      thread_([this](std::stop_token st) { run(std::move(st)); }) {}

LaserControl::~LaserControl() { shutdown(); }

void LaserControl::shutdown() {
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();  // run() stops the worker: emission off, verified
}

PushResult LaserControl::submit(UiCommand command) { return queue_.try_push(std::move(command)); }

LaserLight LaserControl::light() const {
  const auto l = light_.load();
  return l ? *l : LaserLight{};
}

void LaserControl::run(std::stop_token stop) {
  State s;
  auto publish = [&](bool force) {
    LaserStatus ui;
    if (s.worker) {
      const auto snap = s.worker->snapshot();
      if (!force && snap->polls == s.last_polls) return;
      s.last_polls = snap->polls;
      ui = to_ui_status(*snap, s.operator_armed, s.power_setpoint_mw, s.wavelength_setpoint_nm);
      const auto& st = snap->status;
      light_.publish(std::make_shared<LaserLight>(LaserLight{st.state == instruments::LaserState::emitting,
                                                             st.actual_power_mw.value_or(0.0),
                                                             st.actual_wavelength_nm.value_or(0.0)}));
    } else {
      light_.publish(std::make_shared<LaserLight>());
    }
    ui.uri = s.uri;
    board_.update([&](StatusSnapshot& st) {
      const auto connection =
          st.device.laser.connection == Connection::failed && !s.worker ? Connection::failed : ui.connection;
      st.device.laser = ui;
      st.device.laser.connection = connection;
      if (s.worker) st.device.last_contact_s = board_.seconds_since_start();
    });
  };
  auto fail_line = [&](const std::string& text) {
    board_.update([&](StatusSnapshot& st) {
      st.device.error = text;
      board_.append_log(st, LogLevel::warning, text);
    });
  };
  auto send = [&](LaserCommandKind kind, double value, std::string what) {
    if (!s.worker) return fail_line("laser: " + what + " refused: no laser connected");
    s.in_flight.push_back({kind, std::move(what), s.worker->submit(kind, value)});
  };
  auto send_safety = [&](std::string what) {
    if (!s.worker) return;
    s.in_flight.push_back(
        {LaserCommandKind::disable_emission, what, s.worker->submit(LaserCommandKind::disable_emission)});
    // A full worker queue refuses at once (the future is ready): keep it for a retry.
    if (s.in_flight.back().done.wait_for(0s) == std::future_status::ready) {
      auto r = s.in_flight.back().done.get();
      s.in_flight.pop_back();
      if (!r) s.safety_retry.emplace_back(LaserCommandKind::disable_emission, std::move(what));
    }
  };
  auto disconnect = [&] {
    if (!s.worker) return;
    const auto seen = s.worker->stop_verified();  // emission off, a status read, disconnect, join
    s.worker.reset();
    s.in_flight.clear();
    s.safety_retry.clear();
    s.operator_armed = false;
    if (seen)
      board_.log(LogLevel::info, "laser " + s.uri + " disconnected (emission off)");
    else
      board_.log(LogLevel::error, "laser " + s.uri + ": laser state UNKNOWN: the device stopped answering (" +
                                      seen.error().message + "); check the laser");
    s.uri.clear();
    publish(true);
  };
  auto clamp_wavelength = [&](double nm, const char* what) {
    if (!s.worker) return nm;
    const auto id = s.worker->snapshot()->identity;
    if (id.tune_max_nm <= id.tune_min_nm) return nm;
    const double c = std::clamp(nm, id.tune_min_nm, id.tune_max_nm);
    if (c != nm)
      board_.log(LogLevel::warning, fmt::format("{} {:.3f} nm is outside the laser's {:.3f}..{:.3f} nm: {:.3f} nm set",
                                                what, nm, id.tune_min_nm, id.tune_max_nm, c));
    return c;
  };

  auto apply = [&](const UiCommand& c) {
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, cmd::Connect>) {
            disconnect();
            board_.update([&](StatusSnapshot& st) {
              st.device.laser.connection = Connection::connecting;
              st.device.laser.uri = v.uri;
            });
            auto laser = options_.open(v.uri);
            Result<void> started = laser ? Result<void>{} : tl::unexpected(laser.error());
            std::unique_ptr<LaserWorker> worker;
            if (laser) {
              worker = std::make_unique<LaserWorker>(std::move(*laser), instruments::SteadyClock::instance(),
                                                     options_.worker);
              started = worker->start();
            }
            if (!started) {
              const std::string text = "laser " + v.uri + ": " + started.error().message;
              board_.update([&](StatusSnapshot& st) {
                st.device.laser.connection = Connection::failed;
                st.device.error = text;
                board_.append_log(st, LogLevel::error, text);
              });
              return;
            }
            s.worker = std::move(worker);
            s.uri = v.uri;
            const auto id = s.worker->snapshot()->identity;
            s.wavelength_setpoint_nm = s.worker->snapshot()->status.actual_wavelength_nm.value_or(id.tune_min_nm);
            board_.log(LogLevel::info, fmt::format("laser {} connected: {} (max {:.0f} mW, {:.1f}..{:.1f} nm{})", v.uri,
                                                   id.model, id.max_power_mw, id.tune_min_nm, id.tune_max_nm,
                                                   id.has_watchdog ? ", device watchdog" : ", no device watchdog"));
            publish(true);
          } else if constexpr (std::is_same_v<T, cmd::Disconnect>) {
            disconnect();
          } else if constexpr (std::is_same_v<T, cmd::Stop>) {
            s.operator_armed = false;
            send_safety("STOP: emission off, disarmed");
          } else if constexpr (std::is_same_v<T, cmd::Disarm>) {
            s.operator_armed = false;
            send_safety("disarmed (emission off)");
          } else if constexpr (std::is_same_v<T, cmd::SetEmission>) {
            if (!v.on) return send_safety("emission off");
            if (!s.operator_armed) return fail_line("laser: emission refused: not armed by the operator");
            send(LaserCommandKind::enable_emission, 0, "emission on");
          } else if constexpr (std::is_same_v<T, cmd::Arm>) {
            s.operator_armed = true;
            send(LaserCommandKind::arm, 0, "armed");
          } else if constexpr (std::is_same_v<T, cmd::SetPower>) {
            s.power_setpoint_mw = v.power_mw;
            send(LaserCommandKind::set_power_mw, v.power_mw, fmt::format("power setpoint {:.1f} mW", v.power_mw));
          } else if constexpr (std::is_same_v<T, cmd::SetWavelength>) {
            s.wavelength_setpoint_nm = clamp_wavelength(v.wavelength_nm, "wavelength");
            send(LaserCommandKind::set_wavelength_nm, s.wavelength_setpoint_nm,
                 fmt::format("wavelength setpoint {:.3f} nm", s.wavelength_setpoint_nm));
          } else if constexpr (std::is_same_v<T, cmd::ApplyLambdaOpt>) {
            s.wavelength_setpoint_nm = clamp_wavelength(v.wavelength_nm, "lambda_opt");
            send(LaserCommandKind::set_wavelength_nm, s.wavelength_setpoint_nm,
                 fmt::format("lambda_opt applied: wavelength setpoint {:.3f} nm", s.wavelength_setpoint_nm));
          }
        },
        c);
  };

  auto last_publish = std::chrono::steady_clock::now();
  while (!stop.stop_requested()) {
    queue_.wait_for(stop, options_.worker.poll_period);
    if (renew_.exchange(false, std::memory_order_relaxed) && s.worker) s.worker->renew_lease();
    for (auto retry = std::move(s.safety_retry); !retry.empty(); retry.pop_front()) send_safety(retry.front().second);
    // Safety commands first, whatever else is queued; the rest only while the worker has room.
    for (auto pending = queue_.pending(); !pending.empty(); pending = queue_.pending()) {
      if (!is_safety_command(pending.front()) && s.in_flight.size() >= k_max_in_flight) {
        bool any_safety =
            std::any_of(pending.begin(), pending.end(), [](const UiCommand& p) { return is_safety_command(p); });
        if (!any_safety) break;
      }
      auto c = queue_.try_pop();
      if (!c) break;
      apply(*c);
    }
    bool changed = false;
    while (!s.in_flight.empty() && s.in_flight.front().done.wait_for(0s) == std::future_status::ready) {
      auto r = s.in_flight.front().done.get();
      const LaserCommandKind kind = s.in_flight.front().kind;
      const std::string what = std::move(s.in_flight.front().what);
      s.in_flight.pop_front();
      changed = true;
      if (r) {
        board_.log(LogLevel::info, "laser: " + what);
      } else {
        if (kind == LaserCommandKind::arm) s.operator_armed = false;  // the laser refused to arm
        fail_line("laser: " + what + " failed: " + r.error().message);
      }
    }
    // At most 20 status publishes a second unless something happened: each copies the board.
    if (const auto now = std::chrono::steady_clock::now(); changed || now - last_publish >= 50ms) {
      publish(changed);
      last_publish = now;
    }
  }
  if (s.worker) s.worker->stop();
}

}  // namespace ramanbench::core::bench
