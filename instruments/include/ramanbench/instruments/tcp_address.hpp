// TCP endpoints for Modbus TCP, resolved with getaddrinfo on both sides (docs/protocols.md,
// "Host names"): "localhost", "127.0.0.1", "[::1]" and any DNS name. Loopback is 127.0.0.0/8,
// ::1 and ::ffff:127.0.0.0/104.
#pragma once

#include <sys/socket.h>

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments {

struct TcpAddress {
  sockaddr_storage storage{};
  socklen_t length = 0;

  [[nodiscard]] int family() const { return storage.ss_family; }
  [[nodiscard]] bool loopback() const;
  [[nodiscard]] unsigned port() const;
  [[nodiscard]] std::string host_text() const;  // "127.0.0.1", "::1"
  [[nodiscard]] std::string text() const;       // "127.0.0.1:5020", "[::1]:5020"
};

// "[::1]" -> "::1"; anything else unchanged.
std::string unbracket_host(std::string_view host);

// Every address HOST resolves to (numeric hosts are not looked up). "localhost" and names
// under it are 127.0.0.1 then ::1 without a lookup (RFC 6761). An empty HOST is the wildcard
// (0.0.0.0 and ::), for binding. The error names the host and the resolver's reason.
Result<std::vector<TcpAddress>> resolve_tcp(std::string_view host, unsigned port);

// A listening socket on the first of HOST's addresses that binds (SO_REUSEADDR, IPv6 only on
// an IPv6 address); `bound` is the address actually bound, with the kernel's port for port 0.
struct TcpListener {
  int fd = -1;
  TcpAddress bound;
};
Result<TcpListener> listen_tcp_socket(std::string_view host, unsigned port, int backlog);

// A connected socket to the first of HOST's addresses that accepts within `timeout` each.
// The error names every address tried and why it failed.
Result<int> connect_tcp_socket(std::string_view host, unsigned port, std::chrono::milliseconds timeout);

}  // namespace ramanbench::instruments
