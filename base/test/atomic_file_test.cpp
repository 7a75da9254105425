// The atomic writer respects what it writes over: devices, FIFOs and sockets are written
// through, a symlink's target is replaced (the link stays), a replaced file keeps its mode and
// owner, temporaries carry the writer's pid and those of dead writers are removed.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <thread>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/test_support.hpp"

namespace ramanbench {
namespace {

namespace fs = std::filesystem;

struct stat stat_of(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::lstat(p.c_str(), &st), 0) << p;
  return st;
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(AtomicFile, ReplacesARegularFileAndLeavesNoTemporary) {
  test::TempDir dir;
  ASSERT_TRUE(write_file_atomic(dir / "a.csv", "old"));
  ASSERT_TRUE(write_file_atomic(dir / "a.csv", "new"));
  EXPECT_EQ(*read_file(dir / "a.csv"), "new");
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"a.csv"});
}

TEST(AtomicFile, ACharacterDeviceIsWrittenThroughNotReplaced) {
  // A private null device (mknod needs root, as setup.sh and CI run): renamed over, it would
  // become a regular file, as /dev/null did.
  test::TempDir dir;
  const auto node = dir / "null";
  if (::mknod(node.c_str(), S_IFCHR | 0666, ::makedev(1, 3)) != 0) {
    RAMANBENCH_MISSING("root, to make a device node (mknod: " << std::strerror(errno) << ")");
  }
  ASSERT_TRUE(write_file_atomic(node, "spectrum\n"));
  EXPECT_TRUE(S_ISCHR(stat_of(node).st_mode));
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"null"});
}

TEST(AtomicFile, AFifoIsWrittenThroughToItsReader) {
  test::TempDir dir;
  const auto fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] {
    std::ifstream in(fifo);
    got.assign(std::istreambuf_iterator<char>(in), {});
  });
  ASSERT_TRUE(write_file_atomic(fifo, "x,y\n1,2\n"));
  reader.join();
  EXPECT_EQ(got, "x,y\n1,2\n");
  EXPECT_TRUE(S_ISFIFO(stat_of(fifo).st_mode));
}

TEST(AtomicFile, ASocketIsNotRenamedOver) {
  test::TempDir dir;
  const auto sock_path = dir / "s";
  const int s = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(s, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", sock_path.c_str());
  ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  auto w = write_file_atomic(sock_path, "data");
  EXPECT_FALSE(w);  // a listening-less socket cannot be opened for writing: an error, not a rename
  EXPECT_TRUE(S_ISSOCK(stat_of(sock_path).st_mode));
  ::close(s);
}

TEST(AtomicFile, ASymlinksTargetIsReplacedAndTheLinkStays) {
  test::TempDir dir;
  fs::create_directories(dir / "real");
  ASSERT_TRUE(write_file_atomic(dir / "real" / "t.csv", "old"));
  fs::create_symlink("real/t.csv", dir / "link.csv");
  ASSERT_TRUE(write_file_atomic(dir / "link.csv", "new"));
  EXPECT_TRUE(fs::is_symlink(dir / "link.csv"));
  EXPECT_EQ(*read_file(dir / "real" / "t.csv"), "new");
  EXPECT_EQ(names_in(dir / "real"), std::vector<std::string>{"t.csv"});  // the temporary sat beside the target
  // A dangling link creates its target.
  fs::create_symlink("real/fresh.csv", dir / "dangling.csv");
  ASSERT_TRUE(write_file_atomic(dir / "dangling.csv", "made"));
  EXPECT_TRUE(fs::is_symlink(dir / "dangling.csv"));
  EXPECT_EQ(*read_file(dir / "real" / "fresh.csv"), "made");
}

TEST(AtomicFile, AReplacedFileKeepsItsModeAndOwner) {
  test::TempDir dir;
  const auto f = dir / "private.json";
  ASSERT_TRUE(write_file_atomic(f, "{}"));
  ASSERT_EQ(::chmod(f.c_str(), 0600), 0);
  const bool root = ::geteuid() == 0;
  if (root) {
    ASSERT_EQ(::chown(f.c_str(), 12345, 23456), 0);
  }
  ASSERT_TRUE(write_file_atomic(f, "{\"a\": 1}"));
  const auto st = stat_of(f);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  if (root) {
    EXPECT_EQ(st.st_uid, 12345u);
    EXPECT_EQ(st.st_gid, 23456u);
  }
}

TEST(AtomicFile, TemporariesCarryThePidAndDeadWritersOnesAreRemoved) {
  test::TempDir dir;
  const auto target = dir / "s.csv";
  const auto tmp = temp_path_for(target);
  EXPECT_EQ(temp_name_pid(tmp.filename().string()), static_cast<long>(::getpid()));
  EXPECT_TRUE(is_temp_name(tmp.filename().string()));
  EXPECT_FALSE(is_temp_name("s.csv"));
  EXPECT_FALSE(is_temp_name(".s.csv.tmp-abc"));
  // A writer that was killed: its pid is gone (a child that has exited and been reaped).
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);
  const auto dead = dir / (".s.csv.tmp-" + std::to_string(child) + "-0badf00d");
  const auto live = dir / (".s.csv.tmp-" + std::to_string(::getpid()) + "-12345678");  // a writer still at work
  const auto other = dir / (".t.csv.tmp-" + std::to_string(child) + "-0badf00d");      // another target's
  for (const auto& p : {dead, live, other}) std::ofstream(p) << "half";
  ASSERT_TRUE(write_file_atomic(target, "whole"));
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
}

}  // namespace
}  // namespace ramanbench
