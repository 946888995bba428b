#include "gesim/core/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "gesim/core/error.h"

namespace gesim {
namespace {

TEST(AtomicFileTest, WritesThenReadsBack) {
  const auto dir = std::filesystem::temp_directory_path() / "gesim_atomic_file_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "a.txt").string();
  WriteFileAtomically(path, "first");
  WriteFileAtomically(path, "second");
  EXPECT_EQ(ReadFile(path), "second");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);  // no temporary left behind
  std::filesystem::remove_all(dir);
}

class AtomicFileFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("gesim_atomic_file_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  int Entries() const {
    int n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir_)) ++n;
    return n;
  }
  std::filesystem::path dir_;
};

// A FIFO (or a device, issue 16: `gesim new four-bar -o /dev/full` made it a regular file) is
// refused and left as it was.
TEST_F(AtomicFileFolder, AFifoIsRefusedAndKept) {
  const std::string fifo = Path("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    WriteFileAtomically(fifo, "x");
    FAIL() << "a FIFO was written";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pipe: is a FIFO, not a regular file"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
  EXPECT_EQ(Entries(), 1);  // no temporary left behind
  EXPECT_THROW(RequireWritableFilePath(fifo), InputError);
}

TEST_F(AtomicFileFolder, DevicesAndFoldersAreRefused) {
  for (const char* device : {"/dev/null", "/dev/full", "/dev/zero"}) {
    // Checked first, so that a build without the check never renames over a device.
    ASSERT_THROW(RequireWritableFilePath(device), InputError) << device;
    try {
      WriteFileAtomically(device, "x");
      FAIL() << device << " was written";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("is a device"), std::string::npos) << e.what();
    }
    struct stat st {};
    ASSERT_EQ(::stat(device, &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode)) << device;
  }
  std::filesystem::create_directories(Path("sub"));
  EXPECT_THROW(WriteFileAtomically(Path("sub"), "x"), InputError);
  EXPECT_TRUE(std::filesystem::is_directory(Path("sub")));
}

// A symbolic link is written through: the target gets the content, the link stays a link; a
// link to a device is refused like the device.
TEST_F(AtomicFileFolder, SymbolicLinksAreWrittenThrough) {
  std::filesystem::create_directories(Path("results"));
  WriteFileAtomically(Path("results/chart.svg"), "old");
  std::filesystem::create_symlink("results/chart.svg", Path("latest.svg"));
  WriteFileAtomically(Path("latest.svg"), "new");
  EXPECT_TRUE(std::filesystem::is_symlink(Path("latest.svg")));
  EXPECT_EQ(ReadFile(Path("results/chart.svg")), "new");
  EXPECT_EQ(ResolveOutputPath(Path("latest.svg")), Path("results/chart.svg"));

  // A link to a file not yet there creates it; a chain of links is followed to its end.
  std::filesystem::create_symlink(Path("results/later.svg"), Path("later.svg"));
  std::filesystem::create_symlink("later.svg", Path("chain.svg"));
  WriteFileAtomically(Path("chain.svg"), "made");
  EXPECT_EQ(ReadFile(Path("results/later.svg")), "made");
  EXPECT_TRUE(std::filesystem::is_symlink(Path("chain.svg")));

  std::filesystem::create_symlink("/dev/null", Path("null"));
  EXPECT_THROW(WriteFileAtomically(Path("null"), "x"), InputError);
  EXPECT_TRUE(std::filesystem::is_symlink(Path("null")));

  std::filesystem::create_symlink("loop2", Path("loop1"));
  std::filesystem::create_symlink("loop1", Path("loop2"));
  EXPECT_THROW(WriteFileAtomically(Path("loop1"), "x"), InputError);
}

// Two writers never share a temporary file, and a replaced file keeps its permissions.
TEST_F(AtomicFileFolder, UniqueTemporariesAndKeptPermissions) {
  const std::string path = Path("a.txt");
  WriteFileAtomically(path, "first");
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  WriteFileAtomically(path, "second");
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  EXPECT_EQ(ReadFile(path), "second");
  // The temporary a crashed writer would leave (the old name had only the process id) is not
  // the one a new writer uses: the write succeeds and the stale one stays untouched.
  const std::string stale = path + ".tmp." + std::to_string(::getpid());
  {
    std::FILE* f = std::fopen(stale.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fclose(f);
  }
  ASSERT_EQ(::chmod(stale.c_str(), 0400), 0);
  WriteFileAtomically(path, "third");
  EXPECT_EQ(ReadFile(path), "third");
  EXPECT_EQ(Entries(), 2);
}

// Writers of one file on several threads (one process id) never share a temporary: every
// write succeeds, the file ends as one writer's whole content, and no temporary is left.
TEST_F(AtomicFileFolder, ConcurrentWritersEachWriteAWholeFile) {
  const std::string path = Path("shared.txt");
  constexpr int kWriters = 8;
  constexpr int kWrites = 50;
  auto content = [](int writer) {
    return std::string(4096 + writer, static_cast<char>('a' + writer));
  };
  std::vector<std::thread> writers;
  std::vector<int> failures(kWriters, 0);
  for (int w = 0; w < kWriters; ++w) {
    writers.emplace_back([&, w] {
      for (int i = 0; i < kWrites; ++i) {
        try {
          WriteFileAtomically(path, content(w));
        } catch (const InputError&) {
          ++failures[w];
        }
      }
    });
  }
  for (std::thread& t : writers) t.join();
  for (int w = 0; w < kWriters; ++w) EXPECT_EQ(failures[w], 0) << "writer " << w;
  const std::string written = ReadFile(path);
  bool whole = false;
  for (int w = 0; w < kWriters; ++w) whole = whole || written == content(w);
  EXPECT_TRUE(whole) << written.size() << " bytes, not one writer's content";
  EXPECT_EQ(Entries(), 1);
}

// A write that fails half-way (here: the file size limit) leaves the earlier file as it was,
// and no temporary.
TEST_F(AtomicFileFolder, AFailedWriteKeepsTheEarlierFile) {
  const std::string path = Path("result.csv");
  WriteFileAtomically(path, "earlier");
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  // Over the limit write() fails with EFBIG instead of raising SIGXFSZ.
  const auto previous = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  try {
    WriteFileAtomically(path, std::string(1 << 20, 'x'));
  } catch (const InputError& e) {
    threw = true;
    EXPECT_NE(std::string(e.what()).find("result.csv: cannot write"), std::string::npos)
        << e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, previous);
  EXPECT_TRUE(threw);
  EXPECT_EQ(ReadFile(path), "earlier");
  EXPECT_EQ(Entries(), 1);
}

TEST(AtomicFileTest, UnwritableFolderIsAnInputError) {
  EXPECT_THROW(WriteFileAtomically("/nonexistent-folder/x.txt", "x"), InputError);
  EXPECT_THROW(ReadFile("/nonexistent-folder/x.txt"), InputError);
}

// An earlier result (a file, or a link, which is removed itself, not its target) goes; a FIFO
// or a folder of that name is the user's and stays.
TEST_F(AtomicFileFolder, RemoveEarlierResultRemovesFilesAndLinksOnly) {
  WriteFileAtomically(Path("summary.json"), "{}");
  WriteFileAtomically(Path("target.csv"), "t");
  std::filesystem::create_symlink(Path("target.csv"), Path("trajectory.csv"));
  ASSERT_EQ(::mkfifo(Path("fifo").c_str(), 0600), 0);
  std::filesystem::create_directory(Path("folder"));
  for (const char* name : {"summary.json", "trajectory.csv", "fifo", "folder", "absent"}) {
    RemoveEarlierResult(Path(name));
  }
  EXPECT_FALSE(std::filesystem::exists(Path("summary.json")));
  EXPECT_FALSE(
      std::filesystem::is_symlink(std::filesystem::symlink_status(Path("trajectory.csv"))));
  EXPECT_TRUE(std::filesystem::exists(Path("target.csv")));
  EXPECT_TRUE(std::filesystem::is_fifo(Path("fifo")));
  EXPECT_TRUE(std::filesystem::is_directory(Path("folder")));
}

}  // namespace
}  // namespace gesim
