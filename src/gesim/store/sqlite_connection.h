// A thin layer over SQLite's C API for the results database: one connection, its prepared
// statements kept for the connection's life, transactions that roll back unless committed, and
// every SQLite failure turned into a gesim error naming the file and what to do. Private to the
// store module (database.h is its public face).
#ifndef GESIM_STORE_SQLITE_CONNECTION_H_
#define GESIM_STORE_SQLITE_CONNECTION_H_

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>

struct sqlite3;
struct sqlite3_stmt;

namespace gesim::store {

enum class OpenMode {
  kReadWrite,  // creates an empty file if there is none
  // Never writes, never creates a file (not the database, not its -wal or -shm), works on a
  // read-only file in a read-only folder. With no -wal file beside the database (no writer has
  // it open, none was killed mid-run) every committed page is in the file, and SQLite reads it
  // as immutable: no lock and no -shm. With a -wal file it reads with locks through the -wal and
  // -shm that are there (SQLite reads a read-only -shm since 3.22).
  kReadOnly,
};

class SqliteConnection {
 public:
  // Opens `path`: for reading and writing (kReadWrite), creating an empty file if there is
  // none, or for reading only (kReadOnly; the file must exist, and any statement that would
  // write fails with SQLITE_READONLY). A writer waits up to `busy_timeout` for another
  // process's lock before failing. Throws InputError.
  SqliteConnection(const std::string& path, std::chrono::milliseconds busy_timeout,
                   OpenMode mode = OpenMode::kReadWrite);
  ~SqliteConnection();
  SqliteConnection(const SqliteConnection&) = delete;
  SqliteConnection& operator=(const SqliteConnection&) = delete;

  const std::string& path() const { return path_; }
  sqlite3* handle() { return db_; }
  // True when SQLite could only open the file for reading (file permissions), or it was opened
  // with kReadOnly.
  bool read_only() const;

  // Runs statements that return no rows ("BEGIN IMMEDIATE", "CREATE TABLE ...; ...").
  void Execute(const char* sql, std::string_view doing);
  // The prepared statement for `sql`, compiled on first use and kept (SQLITE_PREPARE_PERSISTENT).
  // Use it through Query, which resets it; one Query per statement text at a time.
  sqlite3_stmt* Prepared(const char* sql);
  int64_t last_insert_id() const;

  // Throws the gesim error for SQLite result code `rc`, met while `doing` something: locked,
  // read-only, not a database, corrupt, disk full (InputError), anything else (Error).
  [[noreturn]] void Fail(int rc, std::string_view doing) const;

 private:
  std::string path_;
  std::chrono::milliseconds busy_timeout_;
  OpenMode mode_;
  sqlite3* db_ = nullptr;
  std::unordered_map<std::string, sqlite3_stmt*> statements_;
};

// One use of a prepared statement: bind (1-based), step, read columns (0-based). Its end resets
// the statement and clears the bindings, also when an exception leaves the scope.
class Query {
 public:
  Query(SqliteConnection& connection, const char* sql);
  ~Query();
  Query(const Query&) = delete;
  Query& operator=(const Query&) = delete;

  Query& Bind(int index, int value);
  Query& Bind(int index, int64_t value);
  Query& Bind(int index, double value);  // NaN is stored as NULL
  Query& Bind(int index, std::string_view value);
  Query& BindNull(int index);

  // True when a row is available; false when the statement is done. Throws on failure.
  bool Step();
  // Steps a statement that returns no row (INSERT, UPDATE).
  void Run();

  bool IsNull(int column) const;
  int64_t Int64(int column) const;
  int Int(int column) const;
  double Double(int column) const;  // NULL reads as NaN
  std::string Text(int column) const;

 private:
  SqliteConnection& connection_;
  sqlite3_stmt* statement_;
  std::string sql_;  // for error messages
};

// BEGIN IMMEDIATE on construction: the write lock is taken up front so that two gesim processes
// never deadlock upgrading a read to a write. Rolled back on destruction unless committed.
class Transaction {
 public:
  explicit Transaction(SqliteConnection& connection);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void Commit();

 private:
  SqliteConnection& connection_;
  bool open_ = true;
};

}  // namespace gesim::store

#endif  // GESIM_STORE_SQLITE_CONNECTION_H_
