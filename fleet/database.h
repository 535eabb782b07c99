// database.h: what the registry needs of a SQL database, over SQLite's C
// API and PostgreSQL's libpqxx. Internal: the registry is the only user.
// SQL is written once with ? placeholders; each database's migrations
// (its DDL) are its own.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace gyrocal::fleet {

struct Blob {
  std::string bytes;
};
// NULL, an integer, a real, text or bytes.
using Value = std::variant<std::monostate, int64_t, double, std::string, Blob>;
using Row = std::vector<Value>;

// A column's value read back (PostgreSQL's come as text).
std::string TextOf(const Value& v);
int64_t IntOf(const Value& v);
bool IsNull(const Value& v);
double RealOf(const Value& v);

class Database {
 public:
  virtual ~Database() = default;
  virtual const std::string& name() const = 0;  // for messages (no password)
  virtual bool IsPostgres() const = 0;
  // One statement with ? placeholders; its rows.
  virtual std::vector<Row> Query(const std::string& sql, const std::vector<Value>& params = {}) = 0;
  // An INSERT into a table with an `id` key: the new row's id.
  virtual int64_t Insert(const std::string& sql, const std::vector<Value>& params) = 0;
  // Statements without parameters, one after another (a migration).
  virtual void Script(const std::string& sql) = 0;
  virtual bool TableExists(const std::string& table) = 0;
  // A write transaction: one writer at a time (SQLite: BEGIN IMMEDIATE;
  // PostgreSQL: a transaction holding an advisory lock), so that two
  // writers never both see a spec missing and both add it.
  virtual void BeginWrite() = 0;
  virtual void Commit() = 0;
  virtual void Rollback() = 0;
  // A read transaction: the queries until EndRead see one snapshot and, on
  // SQLite, take the file's shared lock once instead of once a query.
  // PostgreSQL: each query its own statement, as without it.
  virtual void BeginRead() {}
  virtual void EndRead() {}
  // A bytea or blob column's bytes.
  virtual std::string BytesOf(const Value& v) const = 0;
};

// Throws Error naming the file or server.
std::unique_ptr<Database> OpenSqlite(const std::string& path);
std::unique_ptr<Database> OpenPostgres(const std::string& url);

// BeginWrite ... Commit; rolled back when not committed (a throw).
class WriteTransaction {
 public:
  explicit WriteTransaction(Database& db) : db_(db) { db_.BeginWrite(); }
  ~WriteTransaction() {
    if (!done_) try {
        db_.Rollback();
      } catch (...) {
      }
  }
  void Commit() {
    db_.Commit();
    done_ = true;
  }

 private:
  Database& db_;
  bool done_ = false;
};

}  // namespace gyrocal::fleet
