// Database::OpenForReading: the reading commands (gesim report) never write the database. The
// tests run as root in CI, and root ignores file permissions, so a chmod proves nothing there:
// instead a spying SQLite VFS, registered as the default, records how every file is opened. A
// file opened read-only cannot be written through, root or not (write(2) on an O_RDONLY
// descriptor fails), and a -wal or -shm that is never created is never written.
#include <sqlite3.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/store/database.h"
#include "gesim/store/store_test_support.h"

namespace gesim::store {
namespace {

namespace fs = std::filesystem;

// How SQLite opened each file and which it deleted, while registered as the default VFS.
class SpyVfs {
 public:
  SpyVfs() : real_(sqlite3_vfs_find(nullptr)), vfs_(*real_) {
    vfs_.zName = "gesim-test-spy";
    vfs_.pAppData = this;
    vfs_.xOpen = &SpyVfs::Open;
    vfs_.xDelete = &SpyVfs::Delete;
    EXPECT_EQ(sqlite3_vfs_register(&vfs_, /*makeDflt=*/1), SQLITE_OK);
  }
  ~SpyVfs() { sqlite3_vfs_unregister(&vfs_); }
  SpyVfs(const SpyVfs&) = delete;
  SpyVfs& operator=(const SpyVfs&) = delete;

  // Files SQLite opened for writing or creation, and files it deleted ("" when none).
  std::string Writes() const {
    std::string out;
    for (const auto& w : writes_) out += w + "\n";
    return out;
  }
  int opens() const { return opens_; }
  void Clear() {
    writes_.clear();
    opens_ = 0;
  }

 private:
  static int Open(sqlite3_vfs* vfs, sqlite3_filename name, sqlite3_file* file, int flags,
                  int* out_flags) {
    auto* self = static_cast<SpyVfs*>(vfs->pAppData);
    ++self->opens_;
    if ((flags & (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE)) != 0) {
      self->writes_.push_back(std::string("opened for writing: ") + (name ? name : "(temp)"));
    }
    return self->real_->xOpen(self->real_, name, file, flags, out_flags);
  }
  static int Delete(sqlite3_vfs* vfs, const char* name, int sync_dir) {
    auto* self = static_cast<SpyVfs*>(vfs->pAppData);
    self->writes_.push_back(std::string("deleted: ") + name);
    return self->real_->xDelete(self->real_, name, sync_dir);
  }

  sqlite3_vfs* real_;
  sqlite3_vfs vfs_;
  std::vector<std::string> writes_;
  int opens_ = 0;
};

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A gesim database with one run of machine A, closed (so its WAL is checkpointed and gone).
std::string WrittenDatabase(const std::string& folder) {
  const std::string path = folder + "/runs.db";
  Database db = Database::Open(path, MachineA());
  const ModelRecord model = SampleModel("stewart");
  db.StoreModel(model);
  db.InsertRun(SampleRun(model, "sweep-1", 0));
  return path;
}

std::string Message(const std::string& path) {
  try {
    Database::OpenForReading(path, MachineA());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DatabaseReadOnly, OpensEveryFileReadOnlyAndCreatesNothing) {
  const std::string path = WrittenDatabase(FreshTestFolder());
  ASSERT_FALSE(fs::exists(path + "-wal"));
  const std::string before = Bytes(path);
  SpyVfs spy;
  {
    const Database db = Database::OpenForReading(path, MachineA());
    EXPECT_NE(db.machine_id(), 0);
    const std::vector<RunRecord> runs = db.Runs({});
    ASSERT_EQ(runs.size(), 1u);
    EXPECT_EQ(runs.front().key.sweep, "sweep-1");
    EXPECT_FALSE(runs.front().groups.empty());
    EXPECT_TRUE(db.TrainingSamples(true).empty());
    // While the connection is open: a plain read-only WAL connection would have made both.
    EXPECT_FALSE(fs::exists(path + "-wal"));
    EXPECT_FALSE(fs::exists(path + "-shm"));
  }
  EXPECT_GT(spy.opens(), 0);
  EXPECT_EQ(spy.Writes(), "");
  EXPECT_EQ(Bytes(path), before);
  EXPECT_FALSE(fs::exists(path + "-wal"));
  EXPECT_FALSE(fs::exists(path + "-shm"));
}

// The spy sees writes: the writers' Open opens the file for writing (and records the machine).
TEST(DatabaseReadOnly, TheSpySeesTheWritersOpen) {
  const std::string path = WrittenDatabase(FreshTestFolder());
  SpyVfs spy;
  { Database::Open(path, MachineB()); }
  EXPECT_NE(spy.Writes().find("opened for writing: " + path), std::string::npos) << spy.Writes();
}

TEST(DatabaseReadOnly, ThisMachineUnknownReadsNoRunsOfItsOwnAndWritesNothing) {
  const std::string path = WrittenDatabase(FreshTestFolder());
  const std::string before = Bytes(path);
  SpyVfs spy;
  const Database db = Database::OpenForReading(path, MachineB());
  EXPECT_EQ(db.machine_id(), 0);
  EXPECT_TRUE(db.Runs({}).empty());
  RunFilter all;
  all.this_machine_only = false;
  EXPECT_EQ(db.Runs(all).size(), 1u);
  EXPECT_EQ(db.ForeignMachines().size(), 1u);
  EXPECT_EQ(spy.Writes(), "");
  EXPECT_EQ(Bytes(path), before);
}

// While a sweep has the file open its last commits may be in the -wal only: the reader sees
// them (through the -wal and -shm that are there) and creates no file.
TEST(DatabaseReadOnly, ReadsWhatAnOpenWriterCommittedToItsWal) {
  const std::string path = WrittenDatabase(FreshTestFolder());
  Database writer = Database::Open(path, MachineA());
  const ModelRecord model = SampleModel("stewart");
  writer.InsertRun(SampleRun(model, "sweep-1", 1));
  ASSERT_TRUE(fs::exists(path + "-wal"));
  const Database reader = Database::OpenForReading(path, MachineA());
  EXPECT_EQ(reader.Runs({}).size(), 2u);
  writer.InsertRun(SampleRun(model, "sweep-1", 2));
  EXPECT_EQ(reader.Runs({}).size(), 3u);
}

TEST(DatabaseReadOnly, WritesThroughItAreRefused) {
  const std::string path = WrittenDatabase(FreshTestFolder());
  const std::string before = Bytes(path);
  Database db = Database::OpenForReading(path, MachineA());
  const ModelRecord model = SampleModel("other");
  EXPECT_THROW(db.StoreModel(model), Error);
  EXPECT_THROW(db.InsertRun(SampleRun(model, "sweep-2", 0)), Error);
  EXPECT_THROW(db.InsertTrainingSamples("job", {}), Error);
  EXPECT_EQ(Bytes(path), before);
}

// What a user without write permission meets (only meaningful when not root: root can write
// anyway, and the spy tests above are what proves nothing is written).
TEST(DatabaseReadOnly, AReadOnlyFileInAReadOnlyFolderOpens) {
  const std::string folder = FreshTestFolder() + "/locked";
  fs::create_directories(folder);
  const std::string path = WrittenDatabase(folder);
  ASSERT_EQ(chmod(path.c_str(), 0444), 0);
  ASSERT_EQ(chmod(folder.c_str(), 0555), 0);
  std::string error;
  std::size_t runs = 0;
  try {
    runs = Database::OpenForReading(path, MachineA()).Runs({}).size();
  } catch (const std::exception& e) {
    error = e.what();
  }
  chmod(folder.c_str(), 0755);
  chmod(path.c_str(), 0644);
  EXPECT_EQ(error, "");
  EXPECT_EQ(runs, 1u);
  EXPECT_FALSE(fs::exists(path + "-wal"));
  EXPECT_FALSE(fs::exists(path + "-shm"));
}

TEST(DatabaseReadOnly, AFolderAMissingFileAndForeignFilesAreNamed) {
  const std::string folder = FreshTestFolder();
  std::string why = Message(folder);
  EXPECT_NE(why.find("is a folder, not a database"), std::string::npos) << why;
  why = Message(folder + "/missing.db");
  EXPECT_NE(why.find("no such database"), std::string::npos) << why;
  EXPECT_FALSE(fs::exists(folder + "/missing.db"));  // not created
  { std::ofstream(folder + "/empty.db"); }
  why = Message(folder + "/empty.db");
  EXPECT_NE(why.find("empty database"), std::string::npos) << why;
  EXPECT_EQ(fs::file_size(folder + "/empty.db"), 0u);
  {
    std::ofstream text(folder + "/notes.db");
    text << "not a database at all, just some text that is long enough to be a header";
  }
  why = Message(folder + "/notes.db");
  EXPECT_NE(why.find("is not a SQLite database"), std::string::npos) << why;
  {
    sqlite3* other = nullptr;
    ASSERT_EQ(sqlite3_open((folder + "/other.db").c_str(), &other), SQLITE_OK);
    sqlite3_exec(other, "CREATE TABLE t (x)", nullptr, nullptr, nullptr);
    sqlite3_close(other);
  }
  why = Message(folder + "/other.db");
  EXPECT_NE(why.find("not a gesim results database"), std::string::npos) << why;
}

// A path SQLite's URI syntax would misread ('?' starts a query, '#' a fragment, '%' an escape).
TEST(DatabaseReadOnly, PathsWithUriCharactersOpen) {
  const std::string folder = FreshTestFolder() + "/odd ?#%20 name";
  fs::create_directories(folder);
  const std::string path = WrittenDatabase(folder);
  EXPECT_EQ(Database::OpenForReading(path, MachineA()).Runs({}).size(), 1u);
}

}  // namespace
}  // namespace gesim::store
