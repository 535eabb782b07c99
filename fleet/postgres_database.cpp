// The registry's database on a PostgreSQL server, through libpqxx: its
// transactions (pqxx::work), writers serialized by an advisory lock.
#include <pqxx/pqxx>

#include <cstdio>
#include <optional>

#include "calib/error.h"
#include "fleet/database.h"

namespace gyrocal::fleet {

namespace {

// The key of the advisory lock every registry writer takes ('gyrc').
constexpr int64_t kWriterLock = 0x67797263;

// The URL as messages show it: without a password.
std::string Shown(const std::string& url) {
  const size_t scheme = url.find("://"), at = url.find('@');
  if (scheme == std::string::npos || at == std::string::npos) return url;
  const size_t colon = url.find(':', scheme + 3);
  if (colon == std::string::npos || colon > at) return url;
  return url.substr(0, colon) + ":***" + url.substr(at);
}

// ? placeholders as $1, $2, ... (the registry's SQL has no ? in literals).
std::string Numbered(const std::string& sql) {
  std::string out;
  int n = 0;
  for (char c : sql) {
    if (c == '?') out += "$" + std::to_string(++n);
    else out += c;
  }
  return out;
}

std::string Hex(const std::string& bytes) {
  static const char* kDigits = "0123456789abcdef";
  std::string out = "\\x";
  for (unsigned char c : bytes) out += kDigits[c >> 4], out += kDigits[c & 15];
  return out;
}

class PostgresDatabase : public Database {
 public:
  explicit PostgresDatabase(const std::string& url) : name_(Shown(url)) {
    try {
      conn_ = std::make_unique<pqxx::connection>(url);
    } catch (const std::exception& e) {
      throw Error(name_, 0, std::string("cannot connect to the PostgreSQL server: ") + e.what());
    }
  }
  const std::string& name() const override { return name_; }
  bool IsPostgres() const override { return true; }

  std::vector<Row> Query(const std::string& sql, const std::vector<Value>& params) override {
    return Guarded([&] {
      std::vector<std::string> text(params.size());
      std::vector<const char*> args(params.size(), nullptr);
      for (size_t i = 0; i < params.size(); ++i) {
        if (IsNull(params[i])) continue;
        text[i] = std::holds_alternative<Blob>(params[i]) ? Hex(std::get<Blob>(params[i]).bytes) : Literal(params[i]);
        args[i] = text[i].c_str();
      }
      const std::string numbered = Numbered(sql);
      const auto run = [&](pqxx::transaction_base& t) {
        return t.exec_params(numbered, pqxx::prepare::make_dynamic_params(args));
      };
      pqxx::result r;
      if (work_) {
        r = run(*work_);
      } else {
        pqxx::nontransaction t(*conn_);
        r = run(t);
      }
      return Rows(r);
    });
  }
  int64_t Insert(const std::string& sql, const std::vector<Value>& params) override {
    return IntOf(Query(sql + " RETURNING id", params).at(0).at(0));
  }
  void Script(const std::string& sql) override {
    Guarded([&] {
      if (work_) work_->exec(sql);
      else pqxx::nontransaction(*conn_).exec(sql);
      return 0;
    });
  }
  bool TableExists(const std::string& table) override {
    // A scan of the catalog under the statement's snapshot: to_regclass()
    // would answer from the backend's cache, which can still hold "no such
    // table" from before another writer's migration committed.
    return IntOf(Query("SELECT count(*) FROM pg_catalog.pg_tables WHERE schemaname = current_schema() AND tablename = ?",
                       {table})
                     .at(0)
                     .at(0)) > 0;
  }
  void BeginWrite() override {
    Guarded([&] {
      work_ = std::make_unique<pqxx::work>(*conn_);
      work_->exec("SELECT pg_advisory_xact_lock(" + std::to_string(kWriterLock) + ")");
      return 0;
    });
  }
  void Commit() override {
    Guarded([&] {
      work_->commit();
      work_.reset();
      return 0;
    });
  }
  void Rollback() override {
    if (work_) work_->abort();
    work_.reset();
  }
  std::string BytesOf(const Value& v) const override {
    const std::string text = TextOf(v);
    if (text.rfind("\\x", 0) != 0) return text;
    std::string out;
    for (size_t i = 2; i + 1 < text.size(); i += 2) out += static_cast<char>(std::stoi(text.substr(i, 2), nullptr, 16));
    return out;
  }

 private:
  template <class F>
  auto Guarded(F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      work_.reset();
      throw Error(name_, 0, std::string("the PostgreSQL registry: ") + e.what());
    }
  }
  static std::string Literal(const Value& v) {
    if (const auto* d = std::get_if<double>(&v)) {
      char b[40];
      std::snprintf(b, sizeof b, "%.17g", *d);  // exact: float8 reads it back bit for bit
      return b;
    }
    return TextOf(v);
  }
  static std::vector<Row> Rows(const pqxx::result& r) {
    std::vector<Row> rows;
    for (const auto& row : r) {
      Row out;
      for (const auto& field : row) {
        if (field.is_null()) out.emplace_back(std::monostate{});
        else out.emplace_back(std::string(field.c_str(), field.size()));
      }
      rows.push_back(std::move(out));
    }
    return rows;
  }

  std::string name_;
  std::unique_ptr<pqxx::connection> conn_;
  std::unique_ptr<pqxx::work> work_;
};

}  // namespace

std::unique_ptr<Database> OpenPostgres(const std::string& url) { return std::make_unique<PostgresDatabase>(url); }

}  // namespace gyrocal::fleet
