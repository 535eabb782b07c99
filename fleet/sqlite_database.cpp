// The registry's database in one SQLite file (WAL, a busy timeout).
#include <sqlite3.h>

#include <cstdlib>

#include "calib/error.h"
#include "fleet/database.h"

namespace gyrocal::fleet {

std::string TextOf(const Value& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  if (const auto* b = std::get_if<Blob>(&v)) return b->bytes;
  if (const auto* i = std::get_if<int64_t>(&v)) return std::to_string(*i);
  return "";
}
int64_t IntOf(const Value& v) {
  if (const auto* i = std::get_if<int64_t>(&v)) return *i;
  if (const auto* s = std::get_if<std::string>(&v)) return std::strtoll(s->c_str(), nullptr, 10);
  return 0;
}
bool IsNull(const Value& v) { return std::holds_alternative<std::monostate>(v); }
double RealOf(const Value& v) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
  if (const auto* s = std::get_if<std::string>(&v)) return std::strtod(s->c_str(), nullptr);
  return 0;
}

namespace {

// Four writers adding at once wait for each other well within this.
constexpr int kBusyTimeout_ms = 60000;

class SqliteDatabase : public Database {
 public:
  explicit SqliteDatabase(const std::string& path) : path_(path) {
    const int rc = sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
    if (rc != SQLITE_OK) {
      const std::string what = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
      sqlite3_close(db_);
      throw Error(path, 0, "cannot open the fleet database: " + what);
    }
    sqlite3_busy_timeout(db_, kBusyTimeout_ms);
    RefuseOtherProgramsDatabase();
    Script("PRAGMA foreign_keys = ON");
    // WAL: readers do not block the writer; a commit is one append. The
    // mode is kept in the file. synchronous = NORMAL: a commit is not
    // flushed to the disk by itself, so a power cut can lose the last ones,
    // whole; a killed process loses none (SQLite's WAL guarantees).
    Query("PRAGMA journal_mode = WAL", {});
    Script("PRAGMA synchronous = NORMAL");
  }
  ~SqliteDatabase() override { sqlite3_close(db_); }

  // Tables but no schema_version: another program's database, which the
  // registry's tables and WAL mode would change. Refused before either.
  void RefuseOtherProgramsDatabase() {
    const std::vector<Row> tables =
        Query("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%' ORDER BY name", {});
    if (tables.empty() || TableExists("schema_version")) return;
    std::string names;
    for (size_t i = 0; i < tables.size() && i < 3; ++i)
      names += (i ? ", " : "") + std::get<std::string>(tables[i][0]);
    sqlite3_close(db_);
    db_ = nullptr;
    throw Error(path_, 0, "an SQLite database of another program (tables " + names + (tables.size() > 3 ? ", ..." : "") +
                              "; no gyrocal schema_version), not a fleet database; nothing written");
  }

  const std::string& name() const override { return path_; }
  bool IsPostgres() const override { return false; }

  std::vector<Row> Query(const std::string& sql, const std::vector<Value>& params) override {
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) Fail("cannot prepare a statement");
    std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> owned(stmt, sqlite3_finalize);
    for (size_t i = 0; i < params.size(); ++i) Bind(stmt, static_cast<int>(i + 1), params[i]);
    std::vector<Row> rows;
    for (;;) {
      const int rc = sqlite3_step(stmt);
      if (rc == SQLITE_DONE) break;
      if (rc != SQLITE_ROW) Fail("a statement failed");
      rows.push_back(RowOf(stmt));
    }
    return rows;
  }
  int64_t Insert(const std::string& sql, const std::vector<Value>& params) override {
    Query(sql, params);
    return sqlite3_last_insert_rowid(db_);
  }
  void Script(const std::string& sql) override {
    char* message = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
      const std::string what = message ? message : "unknown error";
      sqlite3_free(message);
      throw Error(path_, 0, "the fleet database refused a statement: " + what);
    }
  }
  bool TableExists(const std::string& table) override {
    return IntOf(Query("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = ?", {table})[0][0]) > 0;
  }
  void BeginWrite() override { Script("BEGIN IMMEDIATE"); }
  void Commit() override { Script("COMMIT"); }
  void Rollback() override { Script("ROLLBACK"); }
  void BeginRead() override { Script("BEGIN DEFERRED"); }
  void EndRead() override { Script("COMMIT"); }
  std::string BytesOf(const Value& v) const override { return TextOf(v); }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw Error(path_, 0, "the fleet database: " + what + ": " + sqlite3_errmsg(db_));
  }
  static void Bind(sqlite3_stmt* s, int i, const Value& v) {
    if (const auto* x = std::get_if<int64_t>(&v)) sqlite3_bind_int64(s, i, *x);
    else if (const auto* d = std::get_if<double>(&v)) sqlite3_bind_double(s, i, *d);
    else if (const auto* t = std::get_if<std::string>(&v))
      sqlite3_bind_text(s, i, t->data(), static_cast<int>(t->size()), SQLITE_TRANSIENT);
    else if (const auto* b = std::get_if<Blob>(&v))
      sqlite3_bind_blob(s, i, b->bytes.data(), static_cast<int>(b->bytes.size()), SQLITE_TRANSIENT);
    else sqlite3_bind_null(s, i);
  }
  static Row RowOf(sqlite3_stmt* s) {
    Row row;
    for (int c = 0; c < sqlite3_column_count(s); ++c) {
      switch (sqlite3_column_type(s, c)) {
        case SQLITE_INTEGER: row.emplace_back(static_cast<int64_t>(sqlite3_column_int64(s, c))); break;
        case SQLITE_FLOAT: row.emplace_back(sqlite3_column_double(s, c)); break;
        case SQLITE_NULL: row.emplace_back(std::monostate{}); break;
        default: {
          const auto* p = static_cast<const char*>(sqlite3_column_blob(s, c));
          std::string bytes = p ? std::string(p, static_cast<size_t>(sqlite3_column_bytes(s, c))) : std::string();
          if (sqlite3_column_type(s, c) == SQLITE_BLOB) row.emplace_back(Blob{std::move(bytes)});
          else row.emplace_back(std::move(bytes));
        }
      }
    }
    return row;
  }

  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace

std::unique_ptr<Database> OpenSqlite(const std::string& path) { return std::make_unique<SqliteDatabase>(path); }

}  // namespace gyrocal::fleet
