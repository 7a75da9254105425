// The run journal appears with its header or not at all (a SIGKILL between creating the file
// and writing its header used to leave an empty journal that neither a new run nor --resume
// would take); an existing journal is never touched; no temporary file stays behind.
#include "ramanbench/core/batch/journal.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::core::batch;

TEST(Journal, AppearsWithItsHeaderAndNeverReplacesAnother) {
  test::TempDir dir;
  const auto path = dir / "journal.jsonl";
  {
    auto j = Journal::create(path, 0x1234, 7, "plan");
    ASSERT_TRUE(j) << j.error().message;
  }
  auto st = read_journal(path);
  ASSERT_TRUE(st) << st.error().message;
  EXPECT_EQ(st->plan_hash, 0x1234u);
  EXPECT_EQ(st->total_steps, 7u);
  const auto before = read_file(path);
  ASSERT_TRUE(before);
  auto again = Journal::create(path, 0x9999, 3, "other");
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find(path.string()), std::string::npos) << again.error().message;
  auto after = read_file(path);
  ASSERT_TRUE(after);
  EXPECT_EQ(*after, *before);
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string(), "journal.jsonl") << "left behind: " << e.path();
  // A folder that cannot take it: an error naming the journal, nothing created.
  auto missing = Journal::create(dir / "no-such" / "journal.jsonl", 1, 1, "p");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no-such/journal.jsonl"), std::string::npos) << missing.error().message;
}
