// Device URI parsing: the forms docs/protocols.md, "Device URIs" names, and bad input.
#include <gtest/gtest.h>

#include "ramanbench/instruments/device_uri.hpp"

using namespace ramanbench::instruments;

TEST(DeviceUri, ModbusTcpWithQuery) {
  auto u = parse_device_uri("modbus-tcp://127.0.0.1:1502?unit=1&profile=ramanbench-laser");
  ASSERT_TRUE(u) << u.error().what();
  EXPECT_EQ(u->scheme, "modbus-tcp");
  EXPECT_EQ(u->host, "127.0.0.1");
  EXPECT_EQ(u->port, 1502u);
  EXPECT_EQ(*u->param("profile"), "ramanbench-laser");
  EXPECT_EQ(*u->int_param("unit", 9, 0, 247), 1);
}

TEST(DeviceUri, RtuPathSimAndUsb) {
  auto r = parse_device_uri("modbus-rtu:///dev/ttyUSB0?baud=115200&unit=1");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->path, "/dev/ttyUSB0");
  EXPECT_EQ(*r->int_param("baud", 0, 1200, 4000000), 115200);
  auto s = parse_device_uri("sim:usb2000plus?sample=polystyrene");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->scheme, "sim");
  EXPECT_EQ(s->path, "usb2000plus");
  EXPECT_EQ(*s->param("sample"), "polystyrene");
  auto usb = parse_device_uri("usb://2457:101e");
  ASSERT_TRUE(usb);
  EXPECT_EQ(usb->authority, "2457:101e");
  EXPECT_EQ(usb->host, "2457");
  auto sp = parse_device_uri("sim:laser?name=a%20b");
  ASSERT_TRUE(sp);
  EXPECT_EQ(*sp->param("name"), "a b");
}

TEST(DeviceUri, BadInput) {
  EXPECT_FALSE(parse_device_uri("laser"));
  EXPECT_FALSE(parse_device_uri("modbus-tcp://h:99999"));
  EXPECT_FALSE(parse_device_uri("sim:laser?a=1&a=2"));
  EXPECT_FALSE(parse_device_uri("sim:laser?x=%zz"));
  auto u = parse_device_uri("sim:laser?unit=abc&bogus=1");
  ASSERT_TRUE(u);
  EXPECT_FALSE(u->int_param("unit", 1, 0, 247));
  auto bad = u->allow_only_params({"unit"});
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("bogus"), std::string::npos);
}
