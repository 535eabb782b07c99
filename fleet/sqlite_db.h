// sqlite_db.h: the few calls of SQLite's C API the registry makes, with
// its errors as gyrocal::Error naming the database file. Internal: it
// exposes sqlite3.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>

namespace gyrocal::fleet {

class SqliteDb {
 public:
  // Opens (creating) the file in WAL mode with a busy timeout, so that
  // writers of several processes wait for each other instead of failing.
  explicit SqliteDb(const std::string& path);
  ~SqliteDb();
  SqliteDb(const SqliteDb&) = delete;
  SqliteDb& operator=(const SqliteDb&) = delete;

  void Exec(const std::string& sql);
  int64_t LastInsertId() const { return sqlite3_last_insert_rowid(db_); }
  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void Fail(const std::string& what) const;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

// A prepared statement: Bind from 1, then Step until it returns false.
class Statement {
 public:
  Statement(const SqliteDb& db, const std::string& sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(int i, const std::string& text);
  Statement& Bind(int i, int64_t value);
  Statement& Bind(int i, const std::optional<double>& value);  // none: NULL
  Statement& BindBlob(int i, const std::string& bytes);
  Statement& BindNull(int i);
  bool Step();  // true: a row is ready
  void Reset();

  bool IsNull(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  std::string Text(int col) const;
  int64_t Int(int col) const { return sqlite3_column_int64(stmt_, col); }
  double Real(int col) const { return sqlite3_column_double(stmt_, col); }
  std::optional<double> OptionalReal(int col) const;

 private:
  const SqliteDb& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN IMMEDIATE (the write lock taken at once, so that two writers never
// both read then both write) ... COMMIT; rolled back when not committed.
class WriteTransaction {
 public:
  explicit WriteTransaction(SqliteDb& db);
  ~WriteTransaction();
  void Commit();

 private:
  SqliteDb& db_;
  bool done_ = false;
};

}  // namespace gyrocal::fleet
