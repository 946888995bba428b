#include "gesim/store/sqlite_connection.h"

#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <system_error>

#include "gesim/core/error.h"

namespace gesim::store {

namespace {

// A file: URI for `path` (RFC 3986 as SQLite reads it): '%', '?' and '#' percent-encoded, and an
// empty authority when the path itself starts with "//".
std::string FileUri(const std::string& path, const char* query) {
  std::string uri = path.rfind("//", 0) == 0 ? "file://" : "file:";
  static const char kHex[] = "0123456789ABCDEF";
  for (const char c : path) {
    if (c == '%' || c == '?' || c == '#') {
      uri += '%';
      uri += kHex[static_cast<unsigned char>(c) >> 4];
      uri += kHex[static_cast<unsigned char>(c) & 15];
    } else {
      uri += c;
    }
  }
  return uri + query;
}

bool Exists(const std::string& path) {
  std::error_code error;
  return std::filesystem::exists(path, error);
}

}  // namespace

SqliteConnection::SqliteConnection(const std::string& path, std::chrono::milliseconds busy_timeout,
                                   OpenMode mode)
    : path_(path), busy_timeout_(busy_timeout), mode_(mode) {
  const bool read_only = mode == OpenMode::kReadOnly;
  // Without a -wal file, immutable=1: SQLite takes no lock and opens no -shm, so nothing is
  // created beside the file and a read-only folder is no obstacle (a WAL database opened plainly
  // for reading creates -wal and -shm when its folder lets it, and fails when it does not).
  const std::string name =
      !read_only ? path
                 : FileUri(path, Exists(path + "-wal") ? "?mode=ro" : "?mode=ro&immutable=1");
  const int flags = read_only ? SQLITE_OPEN_READONLY | SQLITE_OPEN_URI | SQLITE_OPEN_NOMUTEX
                              : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(name.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    // sqlite3_open_v2 hands back a connection even when it fails; it carries the message.
    std::string message = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(path + (read_only ? ": cannot open the database for reading (" + message +
                                             "): check that the file exists and is readable"
                                       : ": cannot open or create the database (" + message +
                                             "): check that its folder exists and is writable, "
                                             "or choose another database file"));
  }
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_busy_timeout(db_, static_cast<int>(busy_timeout.count()));
  // A second guard: even a statement that SQLite would let a read-only connection run (a
  // PRAGMA that changes the file header) is refused.
  if (read_only) Execute("PRAGMA query_only = 1", "opening the database for reading");
}

SqliteConnection::~SqliteConnection() {
  for (auto& [sql, statement] : statements_) sqlite3_finalize(statement);
  // The last connection to close checkpoints the WAL into the file and removes it.
  sqlite3_close(db_);
}

bool SqliteConnection::read_only() const { return sqlite3_db_readonly(db_, "main") == 1; }

void SqliteConnection::Execute(const char* sql, std::string_view doing) {
  const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) Fail(rc, doing);
}

sqlite3_stmt* SqliteConnection::Prepared(const char* sql) {
  auto found = statements_.find(sql);
  if (found != statements_.end()) return found->second;
  sqlite3_stmt* statement = nullptr;
  const char* tail = nullptr;
  const int rc = sqlite3_prepare_v3(db_, sql, -1, SQLITE_PREPARE_PERSISTENT, &statement, &tail);
  if (rc != SQLITE_OK) Fail(rc, std::string("preparing \"") + sql + "\"");
  statements_.emplace(sql, statement);
  return statement;
}

int64_t SqliteConnection::last_insert_id() const { return sqlite3_last_insert_rowid(db_); }

void SqliteConnection::Fail(int rc, std::string_view doing) const {
  const std::string message = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
  const std::string what = path_ + ": " + std::string(doing) + ": " + message;
  switch (rc & 0xff) {  // the primary code of an extended one
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      throw InputError(path_ + ": locked by another process for more than " +
                       std::to_string(busy_timeout_.count()) + " ms (" + std::string(doing) +
                       "): wait for the other gesim or sqlite3 process to finish, or use "
                       "another database file");
    case SQLITE_READONLY:
      throw InputError(what +
                       ": the file or its folder is read-only; make both writable or "
                       "choose a database file in a writable folder");
    case SQLITE_CANTOPEN:
      if (mode_ == OpenMode::kReadOnly) {
        throw InputError(what +
                         ": a -wal file lies beside the database (a gesim run has it open, or "
                         "one was stopped) and its -shm cannot be read or made; wait for the run "
                         "to end, or open the database once where its folder is writable");
      }
      throw InputError(what +
                       ": cannot open the file or its -wal/-shm companions; check that "
                       "the folder exists and is writable");
    case SQLITE_NOTADB:
      throw InputError(path_ + " is not a SQLite database (" + message +
                       "): move it away or choose another database file");
    case SQLITE_CORRUPT:
      throw InputError(what +
                       ": the database file is damaged; restore it from a copy or start "
                       "a new database file");
    case SQLITE_FULL:
      throw InputError(what + ": the disk is full; free some space and run again");
    case SQLITE_IOERR:
      throw InputError(what + ": input/output error on the disk holding the database");
    default:
      throw Error(what);
  }
}

Query::Query(SqliteConnection& connection, const char* sql)
    : connection_(connection), statement_(connection.Prepared(sql)), sql_(sql) {}

Query::~Query() {
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
}

Query& Query::Bind(int index, int value) { return Bind(index, int64_t{value}); }

Query& Query::Bind(int index, int64_t value) {
  const int rc = sqlite3_bind_int64(statement_, index, value);
  if (rc != SQLITE_OK) connection_.Fail(rc, "binding a value of \"" + sql_ + "\"");
  return *this;
}

Query& Query::Bind(int index, double value) {
  if (std::isnan(value)) return BindNull(index);
  const int rc = sqlite3_bind_double(statement_, index, value);
  if (rc != SQLITE_OK) connection_.Fail(rc, "binding a value of \"" + sql_ + "\"");
  return *this;
}

Query& Query::Bind(int index, std::string_view value) {
  // SQLITE_TRANSIENT: SQLite copies the text, so a temporary argument may die before Step().
  const int rc = sqlite3_bind_text64(statement_, index, value.data(), value.size(),
                                     SQLITE_TRANSIENT, SQLITE_UTF8);
  if (rc != SQLITE_OK) connection_.Fail(rc, "binding a value of \"" + sql_ + "\"");
  return *this;
}

Query& Query::BindNull(int index) {
  const int rc = sqlite3_bind_null(statement_, index);
  if (rc != SQLITE_OK) connection_.Fail(rc, "binding a value of \"" + sql_ + "\"");
  return *this;
}

bool Query::Step() {
  const int rc = sqlite3_step(statement_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  connection_.Fail(rc, "running \"" + sql_ + "\"");
}

void Query::Run() {
  while (Step()) {
  }
}

bool Query::IsNull(int column) const {
  return sqlite3_column_type(statement_, column) == SQLITE_NULL;
}

int64_t Query::Int64(int column) const { return sqlite3_column_int64(statement_, column); }

int Query::Int(int column) const { return sqlite3_column_int(statement_, column); }

double Query::Double(int column) const {
  if (IsNull(column)) return std::numeric_limits<double>::quiet_NaN();
  return sqlite3_column_double(statement_, column);
}

std::string Query::Text(int column) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(statement_, column));
  if (text == nullptr) return {};
  return std::string(text, static_cast<size_t>(sqlite3_column_bytes(statement_, column)));
}

Transaction::Transaction(SqliteConnection& connection) : connection_(connection) {
  connection_.Execute("BEGIN IMMEDIATE", "starting a write transaction");
}

Transaction::~Transaction() {
  // Also after a failed COMMIT, which leaves the transaction open. Errors are ignored (a
  // destructor must not throw; after the worst failures SQLite has rolled back by itself).
  if (open_) sqlite3_exec(connection_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::Commit() {
  connection_.Execute("COMMIT", "committing");
  open_ = false;
}

}  // namespace gesim::store
