// The RBL-1 Modbus server: libmodbus frames in, LaserSimDevice semantics, libmodbus frames out.
#include "ramanbench/instruments/modbus_sim_server.hpp"
#include "ramanbench/instruments/tcp_address.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/core.h>
#include <modbus.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>

namespace ramanbench::instruments {
namespace {

using Clk = std::chrono::steady_clock;

std::uint16_t be16(const std::uint8_t* p) { return static_cast<std::uint16_t>((p[0] << 8) | p[1]); }

}  // namespace

struct ModbusSimServer::Impl {
  modbus_t* ctx = nullptr;
  modbus_mapping_t* map = nullptr;
  bool rtu = false;
  int listen_fd = -1;
  int master_fd = -1;
  int slave_fd = -1;  // kept open: reading the master gives EIO while no slave is open
  std::string link_path;
  std::vector<int> clients;
  bool hang = false;
  std::chrono::milliseconds late{0};
  std::vector<std::pair<Clk::time_point, SimFault>> scheduled;
  std::string control_buffer;
  std::uint8_t query[MODBUS_TCP_MAX_ADU_LENGTH];

  void close_all() {
    for (int fd : clients) ::close(fd);
    clients.clear();
    if (listen_fd >= 0) ::close(listen_fd);
    listen_fd = -1;
    if (master_fd >= 0) ::close(master_fd);
    master_fd = -1;
    if (slave_fd >= 0) ::close(slave_fd);
    slave_fd = -1;
    if (!link_path.empty()) ::unlink(link_path.c_str());
    link_path.clear();
  }
  ~Impl() {
    close_all();
    if (map) modbus_mapping_free(map);
    if (ctx) modbus_free(ctx);
  }
};

Result<SimFault> parse_sim_fault(std::string_view spec) {
  SimFault f;
  std::string_view s = spec;
  auto bad = [&](std::string_view why) {
    return fail(Errc::invalid_argument, fmt::format("fault '{}': {}", spec, why));
  };
  auto to_ms = [](std::string_view t, std::chrono::milliseconds& out) {
    long v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size() || v < 0 || v > 3600000) return false;
    out = std::chrono::milliseconds(v);
    return true;
  };
  if (const auto at = s.find('@'); at != std::string_view::npos) {
    if (!to_ms(s.substr(at + 1), f.after)) return bad("@AFTER_MS must be 0 ... 3600000");
    s = s.substr(0, at);
  }
  std::string_view value;
  if (const auto eq = s.find('='); eq != std::string_view::npos) {
    value = s.substr(eq + 1);
    s = s.substr(0, eq);
  }
  using K = SimFault::Kind;
  static const std::pair<std::string_view, K> names[] = {{"interlock-open", K::interlock_open},
                                                         {"interlock-close", K::interlock_close},
                                                         {"overtemp", K::overtemp},
                                                         {"overtemp-clear", K::overtemp_clear},
                                                         {"hang", K::hang},
                                                         {"resume", K::resume},
                                                         {"late", K::late},
                                                         {"drop", K::drop},
                                                         {"exit", K::exit}};
  bool found = false;
  for (const auto& [n, k] : names)
    if (n == s) {
      f.kind = k;
      found = true;
    }
  if (!found)
    return bad(
        "unknown fault (interlock-open, interlock-close, overtemp, overtemp-clear, hang, resume, late=MS, drop, exit)");
  if (f.kind == K::late) {
    if (!to_ms(value, f.late) || f.late.count() > 60000) return bad("late=MS needs MS in 0 ... 60000");
  } else if (!value.empty()) {
    return bad("takes no =VALUE");
  }
  return f;
}

ModbusSimServer::ModbusSimServer(LaserSimConfig config, int unit_id)
    : impl_(std::make_unique<Impl>()),
      device_(std::make_unique<LaserSimDevice>(config, Clk::now())),
      unit_id_(unit_id) {
  impl_->map = modbus_mapping_new(LaserSimDevice::k_coils, 0, LaserSimDevice::k_holding, LaserSimDevice::k_input);
}

ModbusSimServer::~ModbusSimServer() { stop(); }

Result<std::string> ModbusSimServer::listen_tcp(const std::string& host, unsigned port) {
  auto listener = listen_tcp_socket(host, port, 8);
  if (!listener) return fail(listener.error().code, "sim laser: " + listener.error().message);
  // A TCP context for framing only: every socket is set on it before a receive or reply.
  impl_->ctx = modbus_new_tcp_pi(listener->bound.host_text().c_str(), std::to_string(listener->bound.port()).c_str());
  if (!impl_->ctx) {
    ::close(listener->fd);
    return fail(Errc::invalid_argument, fmt::format("sim laser: no libmodbus context for {}", listener->bound.text()));
  }
  impl_->listen_fd = listener->fd;
  port_ = listener->bound.port();
  return listener->bound.text();
}

Result<std::string> ModbusSimServer::open_pty(const std::string& link_path) {
  int master = -1;
  int slave = -1;
  char name[128] = {};
  termios tio{};
  cfmakeraw(&tio);
  if (::openpty(&master, &slave, name, &tio, nullptr) != 0)
    return fail(Errc::io_error, fmt::format("sim laser: openpty failed: {}", std::strerror(errno)));
  impl_->rtu = true;
  impl_->master_fd = master;
  impl_->slave_fd = slave;
  impl_->ctx = modbus_new_rtu("/dev/null", 115200, 'N', 8, 1);  // a dummy path: the fd is set below
  modbus_set_slave(impl_->ctx, unit_id_);
  modbus_set_socket(impl_->ctx, master);
  if (!link_path.empty()) {
    ::unlink(link_path.c_str());
    if (::symlink(name, link_path.c_str()) != 0)
      return fail(Errc::io_error,
                  fmt::format("sim laser: cannot create {} -> {}: {}", link_path, name, std::strerror(errno)));
    impl_->link_path = link_path;
  }
  return std::string(name);
}

void ModbusSimServer::start() {
  stop_ = false;
  thread_ = std::thread([this] { run(stop_, -1); });
}

void ModbusSimServer::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  impl_->close_all();
}

void ModbusSimServer::run(const std::atomic<bool>& stop_flag, int control_fd) {
  while (!stop_flag && !stop_ && !exit_requested_) serve_once(10, control_fd);
}

void ModbusSimServer::inject(const SimFault& fault) {
  std::lock_guard lock(mutex_);
  if (fault.after.count() > 0) {
    impl_->scheduled.emplace_back(Clk::now() + fault.after, fault);
  } else {
    apply(fault);
  }
}

void ModbusSimServer::apply(const SimFault& f) {
  using K = SimFault::Kind;
  if (log_) fmt::print("sim laser: fault {}\n", static_cast<int>(f.kind));
  switch (f.kind) {
    case K::interlock_open: device_->set_interlock_closed(false); break;
    case K::interlock_close: device_->set_interlock_closed(true); break;
    case K::overtemp: device_->set_overtemp(true); break;
    case K::overtemp_clear: device_->set_overtemp(false); break;
    case K::hang: impl_->hang = true; break;
    case K::resume:
      impl_->hang = false;
      impl_->late = std::chrono::milliseconds(0);
      break;
    case K::late: impl_->late = f.late; break;
    case K::drop:
      for (int fd : impl_->clients) ::close(fd);
      impl_->clients.clear();
      if (impl_->rtu) {
        // Unplug: the client's next call sees EIO.
        if (impl_->master_fd >= 0) ::close(impl_->master_fd);
        if (impl_->slave_fd >= 0) ::close(impl_->slave_fd);
        impl_->master_fd = impl_->slave_fd = -1;
      }
      break;
    case K::exit: exit_requested_ = true; break;
  }
}

void ModbusSimServer::serve_once(int timeout_ms, int control_fd) {
  std::vector<pollfd> fds;
  {
    std::lock_guard lock(mutex_);
    const auto now = Clk::now();
    device_->step(now);
    for (auto it = impl_->scheduled.begin(); it != impl_->scheduled.end();) {
      if (it->first <= now) {
        apply(it->second);
        it = impl_->scheduled.erase(it);
      } else {
        ++it;
      }
    }
    if (exit_requested_) return;
    if (impl_->listen_fd >= 0) fds.push_back({impl_->listen_fd, POLLIN, 0});
    if (impl_->master_fd >= 0) fds.push_back({impl_->master_fd, POLLIN, 0});
    for (int c : impl_->clients) fds.push_back({c, POLLIN, 0});
  }
  if (control_fd >= 0) fds.push_back({control_fd, POLLIN, 0});
  if (::poll(fds.data(), fds.size(), timeout_ms) <= 0) return;
  for (const auto& p : fds) {
    if (!(p.revents & (POLLIN | POLLHUP | POLLERR))) continue;
    if (p.fd == control_fd) {
      char buf[256];
      const ssize_t n = ::read(control_fd, buf, sizeof buf);
      if (n <= 0) {
        control_fd = -1;  // EOF: no more control input this cycle
        continue;
      }
      impl_->control_buffer.append(buf, static_cast<std::size_t>(n));
      for (std::size_t nl; (nl = impl_->control_buffer.find('\n')) != std::string::npos;) {
        const std::string line = impl_->control_buffer.substr(0, nl);
        impl_->control_buffer.erase(0, nl + 1);
        if (line.empty()) continue;
        if (auto f = parse_sim_fault(line); f) {
          inject(*f);
          fmt::print("sim laser: control: {}\n", line);
        } else {
          fmt::print(stderr, "sim laser: control: {}\n", f.error().message);
        }
        std::fflush(stdout);
      }
      continue;
    }
    std::lock_guard lock(mutex_);
    if (p.fd == impl_->listen_fd) {
      const int c = ::accept(impl_->listen_fd, nullptr, nullptr);
      if (c >= 0) impl_->clients.push_back(c);
      continue;
    }
    const bool still_open = p.fd == impl_->master_fd ||
                            std::find(impl_->clients.begin(), impl_->clients.end(), p.fd) != impl_->clients.end();
    if (!still_open) continue;  // closed by a `drop` fault during this cycle
    modbus_set_socket(impl_->ctx, p.fd);
    const int rc = modbus_receive(impl_->ctx, impl_->query);
    if (rc == -1 && !impl_->rtu) {
      ::close(p.fd);
      std::erase(impl_->clients, p.fd);
      continue;
    }
    if (rc <= 0) continue;  // RTU: a bad frame or one for another unit
    requests_++;
    if (impl_->hang) continue;
    if (impl_->late.count() > 0) {
      std::this_thread::sleep_for(impl_->late);
      device_->step(Clk::now());
    }
    handle_request(p.fd, rc);
  }
}

void ModbusSimServer::handle_request(int fd, int length) {
  modbus_t* ctx = impl_->ctx;
  modbus_set_socket(ctx, fd);
  const std::uint8_t* q = impl_->query;
  const int h = modbus_get_header_length(ctx);
  const int fc = q[h];
  const int addr = be16(q + h + 1);
  const int count = be16(q + h + 3);
  const auto now = Clk::now();
  device_->step(now);
  std::uint8_t code = modbus_exception::none;
  auto* map = impl_->map;
  switch (fc) {
    case MODBUS_FC_READ_COILS: {
      std::vector<bool> bits;
      code = device_->read_coils(addr, count, bits);
      for (std::size_t i = 0; code == 0 && i < bits.size(); ++i)
        map->tab_bits[static_cast<std::size_t>(addr) + i] = bits[i] ? 1 : 0;
      break;
    }
    case MODBUS_FC_READ_HOLDING_REGISTERS:
    case MODBUS_FC_READ_INPUT_REGISTERS: {
      std::vector<std::uint16_t> regs;
      const bool holding = fc == MODBUS_FC_READ_HOLDING_REGISTERS;
      code = holding ? device_->read_holding(addr, count, regs) : device_->read_input(addr, count, regs);
      std::uint16_t* tab = holding ? map->tab_registers : map->tab_input_registers;
      for (std::size_t i = 0; code == 0 && i < regs.size(); ++i) tab[static_cast<std::size_t>(addr) + i] = regs[i];
      break;
    }
    case MODBUS_FC_WRITE_SINGLE_COIL: {
      const int v = be16(q + h + 3);
      code = (v != 0xFF00 && v != 0) ? modbus_exception::illegal_value : device_->write_coil(addr, v == 0xFF00, now);
      break;
    }
    case MODBUS_FC_WRITE_MULTIPLE_COILS: {
      if (count < 1 || addr + count > LaserSimDevice::k_coils) {
        code = modbus_exception::illegal_address;
        break;
      }
      for (int i = 0; i < count && code == 0; ++i)
        code = device_->write_coil(addr + i, (q[h + 6 + i / 8] >> (i % 8)) & 1, now);
      break;
    }
    case MODBUS_FC_WRITE_SINGLE_REGISTER: {
      const std::uint16_t v = be16(q + h + 3);
      code = device_->write_registers(addr, std::span<const std::uint16_t>(&v, 1), true, now);
      break;
    }
    case MODBUS_FC_WRITE_MULTIPLE_REGISTERS: {
      if (count < 1 || count > 123 || h + 6 + 2 * count > length) {
        code = modbus_exception::illegal_value;
        break;
      }
      std::vector<std::uint16_t> values(static_cast<std::size_t>(count));
      for (int i = 0; i < count; ++i) values[static_cast<std::size_t>(i)] = be16(q + h + 6 + 2 * i);
      code = device_->write_registers(addr, values, false, now);
      break;
    }
    default: code = modbus_exception::illegal_function;
  }
  if (code != modbus_exception::none) {
    modbus_reply_exception(ctx, q, code);
  } else {
    modbus_reply(ctx, q, length, map);
  }
}

LaserState ModbusSimServer::state() {
  std::lock_guard lock(mutex_);
  device_->step(Clk::now());
  return device_->state();
}
bool ModbusSimServer::emission_enable() {
  std::lock_guard lock(mutex_);
  return device_->emission_enable();
}
std::uint16_t ModbusSimServer::faults() {
  std::lock_guard lock(mutex_);
  return device_->faults();
}
std::uint16_t ModbusSimServer::heartbeat() {
  std::lock_guard lock(mutex_);
  return device_->heartbeat();
}

}  // namespace ramanbench::instruments
