#include "gesim/core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>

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

TEST(AtomicFileTest, UnwritableFolderIsAnInputError) {
  EXPECT_THROW(WriteFileAtomically("/nonexistent-folder/x.txt", "x"), InputError);
  EXPECT_THROW(ReadFile("/nonexistent-folder/x.txt"), InputError);
}

}  // namespace
}  // namespace gesim
