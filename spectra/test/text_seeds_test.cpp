// The hand-written fuzz seeds (tests/fuzz/seeds/fuzz_text) are small examples of every
// flavour: each must stay a valid file of its flavour, or the fuzzer starts from noise.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/text_format.hpp"
#include "ramanbench/test_support.hpp"

namespace ramanbench::spectra {
namespace {

TEST(TextSeeds, EverySeedParsesAsItsFlavour) {
  const std::map<std::string, std::string> flavour = {
      {"bwtek.txt", "bwtek"},           {"cr_only_bom.csv", "csv"},     {"enlighten.csv", "enlighten"},
      {"european.txt", "whitespace"},   {"generic.csv", "csv"},         {"horiba_labspec.txt", "horiba"},
      {"horiba_plain.txt", "tsv"},      {"jasco.txt", "jasco"},         {"quoted.csv", "csv"},
      {"ramanbench.csv", "ramanbench"}, {"rruff.txt", "rruff"},         {"semicolon_decimal_comma.csv", "csv"},
      {"tab_named.tsv", "tsv"},         {"whitespace.xy", "whitespace"}};
  const auto dir = test::test_data_dir().parent_path() / "fuzz" / "seeds" / "fuzz_text";
  std::size_t seen = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name == "shared-globs.txt") continue;
    SCOPED_TRACE(name);
    ++seen;
    EXPECT_LT(e.file_size(), 4096u);
    auto text = read_file(e.path());
    ASSERT_TRUE(text);
    auto t = parse_text_table(*text, name);
    ASSERT_TRUE(t) << t.error().what();
    ASSERT_TRUE(flavour.count(name)) << "add the new seed here";
    EXPECT_EQ(t->flavour, flavour.at(name));
    auto s = parse_text(*text, name);
    ASSERT_TRUE(s) << s.error().what();
  }
  EXPECT_EQ(seen, flavour.size());
}

}  // namespace
}  // namespace ramanbench::spectra
