// The RBL-1 laser as a real Modbus server on libmodbus (level 2, docs/protocols.md, "Laser simulators"): TCP on
// any address HOST resolves to (port 0 -> the kernel's choice, read back with getsockname) or RTU on a pty master.
// Used in-process by tests (background thread) and by `ramanbench sim laser` (foreground).
// Faults are injected with SimFault, parsed from the same SPEC text on the command line and on
// the simulator's control input.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "ramanbench/instruments/laser_sim_device.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments {

// SPEC: NAME[=VALUE][@AFTER_MS]
//   interlock-open | interlock-close | overtemp | overtemp-clear | hang | resume | late=MS |
//   drop (close client links; RTU: remove the pty = unplug) | exit (stop serving; the CLI exits at once)
struct SimFault {
  enum class Kind : std::uint8_t {
    interlock_open,
    interlock_close,
    overtemp,
    overtemp_clear,
    hang,
    resume,
    late,
    drop,
    exit
  };
  Kind kind = Kind::hang;
  std::chrono::milliseconds late{0};
  std::chrono::milliseconds after{0};
};
Result<SimFault> parse_sim_fault(std::string_view spec);

class ModbusSimServer {
 public:
  explicit ModbusSimServer(LaserSimConfig config, int unit_id = 1);
  ~ModbusSimServer();
  ModbusSimServer(const ModbusSimServer&) = delete;
  ModbusSimServer& operator=(const ModbusSimServer&) = delete;

  // Binds and listens on the first address HOST resolves to (getaddrinfo); returns the address
  // actually bound with the real port: "127.0.0.1:5020", "[::1]:5020".
  Result<std::string> listen_tcp(const std::string& host, unsigned port);
  // Creates a pty; returns the slave's path (optionally also symlinked at `link_path`).
  Result<std::string> open_pty(const std::string& link_path = "");
  [[nodiscard]] unsigned port() const { return port_; }

  void start();  // serves on a background thread
  void stop();   // stops and joins; closes every descriptor
  // Serves on the calling thread until `stop_flag` or an `exit` fault; `control_fd` (e.g.
  // stdin) carries SPEC lines; `on_exit_fault` runs when an exit fault fires.
  void run(const std::atomic<bool>& stop_flag, int control_fd = -1);

  void inject(const SimFault& fault);  // thread-safe; `after` counts from now
  void set_log(bool on) { log_ = on; }

  // Thread-safe views for tests.
  [[nodiscard]] LaserState state();
  [[nodiscard]] bool emission_enable();
  [[nodiscard]] std::uint16_t faults();
  [[nodiscard]] std::uint16_t heartbeat();
  [[nodiscard]] long requests() const { return requests_.load(); }
  [[nodiscard]] bool exit_requested() const { return exit_requested_.load(); }

 private:
  struct Impl;
  void serve_once(int timeout_ms, int control_fd);
  void apply(const SimFault& fault);
  void handle_request(int fd, int length);

  std::unique_ptr<Impl> impl_;
  std::mutex mutex_;
  std::unique_ptr<LaserSimDevice> device_;
  int unit_id_;
  unsigned port_ = 0;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> exit_requested_{false};
  std::atomic<long> requests_{0};
  bool log_ = false;
};

}  // namespace ramanbench::instruments
