// getaddrinfo-based TCP endpoints for the Modbus client and the simulated laser's server.
#include "ramanbench/instruments/tcp_address.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/core.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>

namespace ramanbench::instruments {

bool TcpAddress::loopback() const {
  if (family() == AF_INET) {
    const auto* a = reinterpret_cast<const sockaddr_in*>(&storage);
    return (ntohl(a->sin_addr.s_addr) >> 24) == 127;
  }
  if (family() == AF_INET6) {
    const auto* a = reinterpret_cast<const sockaddr_in6*>(&storage);
    if (IN6_IS_ADDR_LOOPBACK(&a->sin6_addr)) return true;
    return IN6_IS_ADDR_V4MAPPED(&a->sin6_addr) && a->sin6_addr.s6_addr[12] == 127;
  }
  return false;
}

unsigned TcpAddress::port() const {
  if (family() == AF_INET) return ntohs(reinterpret_cast<const sockaddr_in*>(&storage)->sin_port);
  if (family() == AF_INET6) return ntohs(reinterpret_cast<const sockaddr_in6*>(&storage)->sin6_port);
  return 0;
}

std::string TcpAddress::host_text() const {
  char buf[INET6_ADDRSTRLEN] = {};
  if (family() == AF_INET)
    ::inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(&storage)->sin_addr, buf, sizeof buf);
  else if (family() == AF_INET6)
    ::inet_ntop(AF_INET6, &reinterpret_cast<const sockaddr_in6*>(&storage)->sin6_addr, buf, sizeof buf);
  return buf;
}

std::string TcpAddress::text() const {
  return family() == AF_INET6 ? fmt::format("[{}]:{}", host_text(), port()) : fmt::format("{}:{}", host_text(), port());
}

std::string unbracket_host(std::string_view host) {
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
    return std::string(host.substr(1, host.size() - 2));
  return std::string(host);
}

namespace {

// RFC 6761, section 6.3: "localhost" and names under it are loopback without asking a resolver. A
// system with no /etc/hosts (a fresh chroot, a minimal container) would otherwise send the
// name to DNS, which may not answer it, or answer with somebody else's address.
bool is_localhost_name(std::string_view node) {
  std::string lower(node);
  for (auto& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!lower.empty() && lower.back() == '.') lower.pop_back();
  return lower == "localhost" || (lower.size() > 10 && lower.ends_with(".localhost"));
}

std::vector<TcpAddress> localhost_addresses(unsigned port) {
  TcpAddress v4;
  auto* a4 = reinterpret_cast<sockaddr_in*>(&v4.storage);
  a4->sin_family = AF_INET;
  a4->sin_port = htons(static_cast<std::uint16_t>(port));
  a4->sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  v4.length = sizeof(sockaddr_in);
  TcpAddress v6;
  auto* a6 = reinterpret_cast<sockaddr_in6*>(&v6.storage);
  a6->sin6_family = AF_INET6;
  a6->sin6_port = htons(static_cast<std::uint16_t>(port));
  a6->sin6_addr = in6addr_loopback;
  v6.length = sizeof(sockaddr_in6);
  return {v4, v6};
}

}  // namespace

Result<std::vector<TcpAddress>> resolve_tcp(std::string_view host, unsigned port) {
  const std::string node = unbracket_host(host);
  if (is_localhost_name(node)) return localhost_addresses(port);
  const std::string service = std::to_string(port);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICSERV | (node.empty() ? AI_PASSIVE : 0);
  addrinfo* list = nullptr;
  const int rc = ::getaddrinfo(node.empty() ? nullptr : node.c_str(), service.c_str(), &hints, &list);
  if (rc != 0) {
    const std::string why = rc == EAI_SYSTEM ? std::strerror(errno) : ::gai_strerror(rc);
    return fail(Errc::not_found, fmt::format("host '{}': {}", host, why));
  }
  std::vector<TcpAddress> out;
  for (const addrinfo* p = list; p; p = p->ai_next) {
    if (p->ai_addrlen > sizeof(sockaddr_storage)) continue;
    TcpAddress a;
    std::memcpy(&a.storage, p->ai_addr, p->ai_addrlen);
    a.length = p->ai_addrlen;
    out.push_back(a);
  }
  ::freeaddrinfo(list);
  if (out.empty()) return fail(Errc::not_found, fmt::format("host '{}': no TCP address", host));
  return out;
}

Result<TcpListener> listen_tcp_socket(std::string_view host, unsigned port, int backlog) {
  auto addresses = resolve_tcp(host, port);
  if (!addresses) return tl::unexpected(addresses.error());
  std::string tried;
  for (const auto& a : *addresses) {
    const int fd = ::socket(a.family(), SOCK_STREAM | SOCK_CLOEXEC, 0);
    int e = errno;
    if (fd >= 0) {
      const int one = 1;
      ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
      if (a.family() == AF_INET6) ::setsockopt(fd, IPPROTO_IPV6, IPV6_V6ONLY, &one, sizeof one);
      if (::bind(fd, reinterpret_cast<const sockaddr*>(&a.storage), a.length) == 0 && ::listen(fd, backlog) == 0) {
        TcpListener l;
        l.fd = fd;
        l.bound.length = sizeof l.bound.storage;
        if (::getsockname(fd, reinterpret_cast<sockaddr*>(&l.bound.storage), &l.bound.length) != 0) l.bound = a;
        return l;
      }
      e = errno;
      ::close(fd);
    }
    tried += fmt::format("{}{}: {}", tried.empty() ? "" : "; ", a.text(), std::strerror(e));
  }
  return fail(Errc::io_error, fmt::format("cannot listen on '{}' port {} ({})", host, port, tried));
}

Result<int> connect_tcp_socket(std::string_view host, unsigned port, std::chrono::milliseconds timeout) {
  auto addresses = resolve_tcp(host, port);
  if (!addresses) return tl::unexpected(addresses.error());
  std::string tried;
  for (const auto& a : *addresses) {
    const int fd = ::socket(a.family(), SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    int e = errno;
    if (fd >= 0) {
      int rc = ::connect(fd, reinterpret_cast<const sockaddr*>(&a.storage), a.length);
      e = errno;
      if (rc != 0 && e == EINPROGRESS) {
        pollfd p{fd, POLLOUT, 0};
        rc = ::poll(&p, 1, static_cast<int>(timeout.count()));
        if (rc == 1) {
          socklen_t len = sizeof e;
          ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &e, &len);
          rc = e == 0 ? 0 : -1;
        } else {
          e = rc == 0 ? ETIMEDOUT : errno;
          rc = -1;
        }
      }
      if (rc == 0) {
        ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
        const int one = 1;
        ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        return fd;
      }
      ::close(fd);
    }
    tried += fmt::format("{}{}: {}", tried.empty() ? "" : "; ", a.text(), std::strerror(e));
  }
  return fail(Errc::io_error, fmt::format("cannot connect to '{}' port {} ({})", host, port, tried));
}

}  // namespace ramanbench::instruments
