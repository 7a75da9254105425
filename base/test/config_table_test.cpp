// Checked TOML reading: types, unknown keys and line numbers in every message.
#include <gtest/gtest.h>

#include "ramanbench/base/config_table.hpp"

using namespace ramanbench;

namespace {
constexpr const char* k_doc = R"(title = "plan"
count = 3

[baseline]
method = "arpls"
lam = 1e5
max_iter = 50
coeffs = [1, 2.5, 3]
flag = true

[[sample]]
name = "a"

[[sample]]
name = "b"
)";
}  // namespace

TEST(ConfigTable, ReadsTypedValues) {
  auto doc = ConfigDocument::parse(k_doc, "plan.toml");
  ASSERT_TRUE(doc) << doc.error().message;
  const auto root = (*doc)->root();
  EXPECT_EQ(*root.required_string("title"), "plan");
  EXPECT_EQ(*root.integer_or("count", 0), 3);
  EXPECT_DOUBLE_EQ(*root.number_or("count", 0), 3.0);  // integers are numbers
  auto b = root.table("baseline");
  ASSERT_TRUE(b && *b);
  EXPECT_DOUBLE_EQ(*(*b)->required_number("lam"), 1e5);
  EXPECT_EQ(**(*b)->number_array("coeffs"), (std::vector<double>{1, 2.5, 3}));
  EXPECT_TRUE(*(*b)->boolean_or("flag", false));
  EXPECT_EQ(*(*b)->string_or("missing", "x"), "x");
  auto samples = root.table_array("sample");
  ASSERT_TRUE(samples);
  ASSERT_EQ(samples->size(), 2u);
  EXPECT_EQ(*(*samples)[1].required_string("name"), "b");
  EXPECT_EQ((*samples)[1].path(), "sample[1]");
}

TEST(ConfigTable, ErrorsNameFileLineAndKey) {
  auto doc = ConfigDocument::parse(k_doc, "plan.toml");
  ASSERT_TRUE(doc);
  const auto b = **(*doc)->root().table("baseline");
  auto r = b.required_string("lam");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "plan.toml:6: key 'baseline.lam': expected a string, found a number");
  auto u = b.allow_only({"method", "lam", "max_iter", "coeffs"});
  ASSERT_FALSE(u);
  EXPECT_NE(u.error().message.find("plan.toml:9: key 'baseline.flag': unknown key"), std::string::npos);
  auto m = b.required_number("p");
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("'baseline.p': is required"), std::string::npos);
}

TEST(ConfigTable, SyntaxErrorNamesLineAndColumn) {
  auto doc = ConfigDocument::parse("a = 1\nb = = 2\n", "bad.toml");
  ASSERT_FALSE(doc);
  EXPECT_EQ(doc.error().code, Errc::parse_error);
  EXPECT_NE(doc.error().message.find("bad.toml:2:"), std::string::npos);
  auto missing = ConfigDocument::load("/nonexistent/plan.toml");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/nonexistent/plan.toml"), std::string::npos);
}
