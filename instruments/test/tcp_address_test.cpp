// TcpAddress: what counts as loopback, the printed form, and a listener and a Modbus client
// that meet through host names (127.0.0.1, localhost, [::1]).
#include "ramanbench/instruments/tcp_address.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include "ramanbench/instruments/modbus_client.hpp"
#include "ramanbench/instruments/modbus_sim_server.hpp"

using namespace ramanbench::instruments;

namespace {

bool loopback(const char* host) {
  auto a = resolve_tcp(host, 1);
  EXPECT_TRUE(a) << host << ": " << a.error().message;
  if (!a) return false;
  for (const auto& x : *a)
    if (!x.loopback()) return false;
  return true;
}

}  // namespace

TEST(TcpAddress, LoopbackIsAllOf127And6LoopbackAndNothingElse) {
  EXPECT_TRUE(loopback("127.0.0.1"));
  EXPECT_TRUE(loopback("127.255.3.4"));
  EXPECT_TRUE(loopback("::1"));
  EXPECT_TRUE(loopback("[::1]"));
  EXPECT_TRUE(loopback("::ffff:127.0.0.9"));
  EXPECT_TRUE(loopback("localhost"));
  EXPECT_FALSE(loopback("128.0.0.1"));
  EXPECT_FALSE(loopback("10.0.0.1"));
  EXPECT_FALSE(loopback("0.0.0.0"));
  EXPECT_FALSE(loopback("::"));
  EXPECT_FALSE(loopback("::ffff:10.0.0.1"));
  EXPECT_FALSE(loopback(""));  // the wildcard
}

TEST(TcpAddress, PrintedFormBracketsIpv6) {
  auto v4 = resolve_tcp("127.0.0.1", 5020);
  ASSERT_TRUE(v4);
  EXPECT_EQ(v4->front().text(), "127.0.0.1:5020");
  auto v6 = resolve_tcp("[::1]", 5020);
  ASSERT_TRUE(v6);
  EXPECT_EQ(v6->front().text(), "[::1]:5020");
  EXPECT_EQ(unbracket_host("[fe80::1]"), "fe80::1");
  EXPECT_EQ(unbracket_host("localhost"), "localhost");
}

TEST(TcpAddress, LocalhostNamesNeedNoResolver) {
  for (const char* name : {"localhost", "LocalHost.", "laser.localhost"}) {
    auto a = resolve_tcp(name, 502);
    ASSERT_TRUE(a) << name;
    ASSERT_EQ(a->size(), 2u) << name;
    EXPECT_EQ((*a)[0].text(), "127.0.0.1:502");
    EXPECT_EQ((*a)[1].text(), "[::1]:502");
  }
  EXPECT_FALSE(resolve_tcp("localhost.invalid", 1));  // a name that only starts with localhost is looked up
}

TEST(TcpAddress, UnknownNameNamesTheHost) {
  auto a = resolve_tcp("no-such-host.invalid", 1);
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find("host 'no-such-host.invalid'"), std::string::npos) << a.error().message;
}

TEST(TcpAddress, ListenerReportsTheBoundAddressAndKernelPort) {
  auto l = listen_tcp_socket("localhost", 0, 4);
  ASSERT_TRUE(l) << l.error().message;
  EXPECT_TRUE(l->bound.loopback());
  EXPECT_GT(l->bound.port(), 0u);
  auto c = connect_tcp_socket("localhost", l->bound.port(), std::chrono::milliseconds(1000));
  ASSERT_TRUE(c) << c.error().message;
  ::close(*c);
  ::close(l->fd);
  // Nothing listens there any more: the error names the address tried and why.
  auto refused = connect_tcp_socket(l->bound.host_text(), l->bound.port(), std::chrono::milliseconds(1000));
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find(l->bound.text() + ": Connection refused"), std::string::npos)
      << refused.error().message;
}

// The simulated laser served on IPv6 loopback, read by the Modbus client through names.
TEST(TcpAddress, ModbusClientReachesTheSimulatorByNameAndOnIpv6) {
  for (const char* listen : {"127.0.0.1", "[::1]", "localhost"}) {
    ModbusSimServer server(LaserSimConfig{});
    auto where = server.listen_tcp(listen, 0);
    ASSERT_TRUE(where) << listen << ": " << where.error().message;
    EXPECT_EQ(where->find("localhost"), std::string::npos) << *where;
    server.start();
    const std::string bound_host = where->substr(0, where->rfind(':'));
    for (const std::string& host : {bound_host, std::string(listen)}) {
      ModbusTcpOptions o;
      o.host = host;
      o.port = server.port();
      auto client = make_modbus_tcp_client(o);
      auto c = client->connect();
      ASSERT_TRUE(c) << host << ": " << c.error().detail;
      auto state = client->read_input(0, 1);
      ASSERT_TRUE(state) << host << ": " << state.error().detail;
      EXPECT_EQ((*state)[0], 1) << host;  // ARMED
    }
    server.stop();
  }
}
