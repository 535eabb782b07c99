#include "fleet/registry.h"

#include <algorithm>
#include <cctype>
#include <map>

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <cmath>

#include "calib/error.h"
#include "fleet/database.h"

namespace gyrocal::fleet {

namespace {

// kMigrations[v] takes a database from schema v to v + 1, in either
// database: {ID}, {INT}, {REAL} and {BLOB} become each one's types. Append
// only: a released step is never edited.
const char* const kMigrations[] = {
    // 0 -> 1
    R"sql(
CREATE TABLE units (
  id {ID},
  serial TEXT NOT NULL,
  model TEXT NOT NULL,
  lot TEXT,
  sensor TEXT NOT NULL CHECK (sensor IN ('gyro', 'triad', 'imu')),
  UNIQUE (serial, model));
CREATE TABLE calibrations (
  id {ID},
  unit_id {INT} NOT NULL REFERENCES units(id),
  test_date TEXT NOT NULL,
  test_date_source TEXT,
  plan TEXT,
  plan_sha256 TEXT,
  data_sha256 TEXT NOT NULL,
  gyrocal_version TEXT,
  spec_sha256 TEXT NOT NULL UNIQUE,
  spec_file TEXT,
  spec {BLOB} NOT NULL,
  added_utc TEXT NOT NULL,
  UNIQUE (unit_id, data_sha256));
CREATE TABLE parameters (
  calibration_id {INT} NOT NULL REFERENCES calibrations(id),
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  value {REAL},
  sigma {REAL},
  state TEXT NOT NULL CHECK (state IN ('value', 'not_significant', 'undetermined', 'fixed')),
  unit TEXT NOT NULL,
  PRIMARY KEY (calibration_id, name));
CREATE TABLE acceptance (
  calibration_id {INT} NOT NULL REFERENCES calibrations(id),
  limits_sha256 TEXT NOT NULL,
  rule TEXT NOT NULL,
  coverage_k {REAL} NOT NULL,
  verdict TEXT NOT NULL CHECK (verdict IN ('PASS', 'FAIL', 'INCONCLUSIVE')),
  judged_utc TEXT NOT NULL,
  gyrocal_version TEXT NOT NULL,
  PRIMARY KEY (calibration_id, limits_sha256));
CREATE TABLE acceptance_results (
  calibration_id {INT} NOT NULL,
  limits_sha256 TEXT NOT NULL,
  position INTEGER NOT NULL,
  key TEXT NOT NULL,
  limit_text TEXT NOT NULL,
  lo {REAL},
  hi {REAL},
  determined INTEGER NOT NULL,
  value {REAL},
  verdict TEXT NOT NULL CHECK (verdict IN ('PASS', 'FAIL', 'INCONCLUSIVE')),
  PRIMARY KEY (calibration_id, limits_sha256, position),
  FOREIGN KEY (calibration_id, limits_sha256) REFERENCES acceptance(calibration_id, limits_sha256));
CREATE TABLE failed_jobs (
  id {ID},
  serial TEXT NOT NULL,
  lot TEXT,
  plan TEXT NOT NULL,
  data TEXT NOT NULL,
  error TEXT NOT NULL,
  time_utc TEXT NOT NULL,
  UNIQUE (serial, plan, data, error));
CREATE INDEX calibrations_by_unit ON calibrations(unit_id, test_date);
CREATE INDEX units_by_lot ON units(lot);
)sql",
    // 1 -> 2: why an acceptance's verdict is not its rows' (the spec's
    // warnings made a PASS INCONCLUSIVE); NULL when it is.
    R"sql(
ALTER TABLE acceptance ADD COLUMN reason TEXT;
)sql",
};
static_assert(sizeof kMigrations / sizeof kMigrations[0] == kSchemaVersion, "one migration per schema version");

std::string InDialect(std::string sql, bool postgres) {
  const std::pair<const char*, const char*> types[] = {
      {"{ID}", postgres ? "BIGSERIAL PRIMARY KEY" : "INTEGER PRIMARY KEY"},
      {"{INT}", postgres ? "BIGINT" : "INTEGER"},
      {"{REAL}", postgres ? "DOUBLE PRECISION" : "REAL"},
      {"{BLOB}", postgres ? "BYTEA" : "BLOB"}};
  for (const auto& [token, type] : types)
    for (size_t at; (at = sql.find(token)) != std::string::npos;) sql.replace(at, std::string(token).size(), type);
  return sql;
}

int ReadVersion(Database& db) {
  if (!db.TableExists("schema_version")) return 0;
  const auto rows = db.Query("SELECT version FROM schema_version");
  return rows.empty() ? 0 : static_cast<int>(IntOf(rows[0][0]));
}

const char* const kCalibrationColumns =
    "c.id, u.serial, u.model, coalesce(u.lot, ''), u.sensor, c.test_date, coalesce(c.test_date_source, ''), "
    "coalesce(c.plan, ''), coalesce(c.plan_sha256, ''), c.data_sha256, c.spec_sha256, coalesce(c.spec_file, ''), "
    "coalesce(c.gyrocal_version, ''), c.added_utc, "
    "(SELECT count(*) FROM parameters p WHERE p.calibration_id = c.id)";

CalibrationRow CalibrationOf(const Row& row) {
  CalibrationRow r;
  r.id = IntOf(row[0]);
  std::string* texts[] = {&r.serial, &r.model, &r.lot, &r.sensor, &r.test_date, &r.test_date_source, &r.plan,
                          &r.plan_sha256, &r.data_sha256, &r.spec_sha256, &r.spec_file, &r.gyrocal_version,
                          &r.added_utc};
  for (int i = 0; i < 13; ++i) *texts[i] = TextOf(row[i + 1]);
  r.parameters = IntOf(row[14]);
  return r;
}

Value TextOrNull(const std::string& s) { return s.empty() ? Value{} : Value{s}; }
Value RealOrNull(const std::optional<double>& x) { return x ? Value{*x} : Value{}; }

// Why a unit of this sensor and lot (lot "": none yet) cannot take the
// spec, "" when it can: a unit is one kind of sensor and belongs to one lot.
// `by`: the spec of this add that gave them, or "" for the registry.
std::string UnitRefusal(const std::string& sensor, const std::string& lot, const std::string& by,
                        const SpecRecord& r) {
  const std::string unit = "unit " + QuotedField(r.serial) + (by.empty() ? " is registered" : " is");
  const std::string whose = by.empty() ? "" : " by " + by + " (given before it)";
  const auto a = [](const std::string& kind) { return (kind == "imu" ? "an " : "a ") + kind; };
  if (sensor != r.sensor)
    return unit + (by.empty() ? " as " : " ") + a(sensor) + whose + ", this spec is " + a(r.sensor) + "'s";
  if (!r.lot.empty() && !lot.empty() && lot != r.lot)
    return unit + " in lot " + QuotedField(lot) + whose + ", not " + QuotedField(r.lot);
  return "";
}

// The unit's id, made when new; its lot set when it had none.
int64_t UnitId(Database& db, const SpecRecord& r) {
  const auto found = db.Query("SELECT id, coalesce(lot, ''), sensor FROM units WHERE serial = ? AND model = ?",
                              {r.serial, r.model});
  if (found.empty())
    return db.Insert("INSERT INTO units (serial, model, lot, sensor) VALUES (?, ?, ?, ?)",
                     {r.serial, r.model, TextOrNull(r.lot), r.sensor});
  const int64_t id = IntOf(found[0][0]);
  const std::string lot = TextOf(found[0][1]), sensor = TextOf(found[0][2]);
  const std::string refusal = UnitRefusal(sensor, lot, "", r);
  if (!refusal.empty()) throw Error(r.path, 0, refusal);
  if (lot.empty() && !r.lot.empty()) db.Query("UPDATE units SET lot = ? WHERE id = ?", {r.lot, id});
  return id;
}

int64_t g_changes_committed = 0;

void InsertParameters(Database& db, int64_t calibration_id, const SpecRecord& r) {
  int64_t position = 0;
  for (const ParameterRow& p : r.parameters)
    db.Query("INSERT INTO parameters (calibration_id, position, name, value, sigma, state, unit) "
             "VALUES (?, ?, ?, ?, ?, ?, ?)",
             {calibration_id, position++, p.name, RealOrNull(p.value), RealOrNull(p.sigma),
              std::string(ParamStateName(p.state)), p.unit});
}

}  // namespace

DbUrl ParseDbUrl(const std::string& url) {
  if (url.rfind("postgresql://", 0) == 0 || url.rfind("postgres://", 0) == 0) return {true, url};
  if (url.rfind("sqlite:", 0) == 0) {
    std::string path = url.substr(7);
    if (path.rfind("//", 0) == 0) path = path.substr(2);  // sqlite://PATH
    if (path.empty()) throw Error(url, 0, "the --db URL names no file (sqlite:PATH)");
    return {false, path};
  }
  // A scheme of letters before the first ':' (not a path's folder) that is
  // neither of ours is a typo ('sqlit:f.db'), never a file name to create.
  const size_t colon = url.find(':');
  const bool scheme = colon != std::string::npos && colon >= 2 &&
                      std::all_of(url.begin(), url.begin() + static_cast<std::ptrdiff_t>(colon),
                                  [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '+'; });
  if (scheme || url.find("://") != std::string::npos)
    throw Error(url, 0, "unknown database URL: use sqlite:PATH or postgresql://host/db");
  if (url.empty()) throw Error("--db is empty (sqlite:PATH or postgresql://host/db)");
  return {false, url};
}

namespace {

// Whether the SQLite file exists; throws Error, before SQLite opens it (and
// makes a journal beside it), for anything but a fleet database: a device,
// a FIFO, a folder, an empty or other file (someone's input), ":memory:".
bool ExistingSqliteFile(const std::string& path) {
  if (path == ":memory:" || path.rfind("file:", 0) == 0)
    throw Error(path, 0, "not a fleet database file (an in-memory database keeps nothing); use sqlite:PATH");
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return false;
    throw Error(path, 0, std::string("cannot read the fleet database: ") + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode))
    throw Error(path, 0, std::string("not a fleet database: ") +
                             (S_ISDIR(st.st_mode) ? "a folder" : S_ISFIFO(st.st_mode) ? "a FIFO" : "not a regular file") +
                             "; nothing written");
  static const char kHeader[16] = {'S', 'Q', 'L', 'i', 't', 'e', ' ', 'f', 'o', 'r', 'm', 'a', 't', ' ', '3', '\0'};
  char head[16] = {};
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw Error(path, 0, std::string("cannot read the fleet database: ") + std::strerror(errno));
  const size_t n = std::fread(head, 1, sizeof head, f);
  std::fclose(f);
  if (n != sizeof head || std::memcmp(head, kHeader, sizeof head) != 0)
    throw Error(path, 0, std::string("not a fleet database (") + (n == 0 ? "an empty file" : "no SQLite header") +
                             "); a new database is made only where no file exists; nothing written");
  return true;
}

}  // namespace

void RefuseNonDatabase(const std::string& url) {
  const DbUrl u = ParseDbUrl(url);
  if (!u.postgres) ExistingSqliteFile(u.target);
}

Registry::Registry(const std::string& url, bool create) {
  const DbUrl u = ParseDbUrl(url);
  if (u.postgres) {
    db_ = OpenPostgres(u.target);
    Migrate();
    return;
  }
  if (!ExistingSqliteFile(u.target)) {
    if (!create) throw Error(u.target, 0, "no such fleet database (gyrocal fleet add makes one)");
    CreateSqlite(u.target);
  }
  db_ = OpenSqlite(u.target);
  Migrate();
}

// Made whole under another name, then linked to its own: the name never
// shows an empty file, so a writer racing this one opens a database (or
// makes its own and finds the name taken: it opens the first). Its mode is
// any new file's, 0666 less the umask (mkstemp's is 0600: a registry a lab
// shares would be its maker's alone); SQLite gives its -wal and -shm the
// database's.
void Registry::CreateSqlite(const std::string& path) {
  std::string tmp = path + ".new-XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) throw Error(path, 0, std::string("cannot make the fleet database: ") + std::strerror(errno));
  const mode_t mask = ::umask(0);
  ::umask(mask);
  const bool moded = ::fchmod(fd, 0666 & ~mask) == 0;
  const int mode_errno = errno;
  ::close(fd);
  if (!moded) {
    ::unlink(tmp.c_str());
    throw Error(path, 0, std::string("cannot make the fleet database: ") + std::strerror(mode_errno) +
                             "; nothing written");
  }
  const auto remove_tmp = [&] {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) ::unlink((tmp + suffix).c_str());
  };
  try {
    db_ = OpenSqlite(tmp);
    Migrate();
    db_.reset();  // closed: its WAL folded into the file
  } catch (...) {
    db_.reset();
    remove_tmp();
    throw;
  }
  const int rc = ::link(tmp.c_str(), path.c_str());
  const int link_errno = errno;
  remove_tmp();
  if (rc != 0 && link_errno != EEXIST)
    throw Error(path, 0, std::string("cannot make the fleet database: ") + std::strerror(link_errno));
}

Registry::~Registry() = default;

void Registry::Migrate() {
  if (ReadVersion(*db_) == kSchemaVersion) return;  // the common case: no lock taken
  WriteTransaction tx(*db_);  // one opener migrates; the others wait, then see it done
  int v = ReadVersion(*db_);
  if (v > kSchemaVersion)
    throw Error(db_->name(), 0, "the fleet database has schema " + std::to_string(v) + ", newer than this gyrocal's (" +
                                    std::to_string(kSchemaVersion) + "): use a newer gyrocal");
  if (v == kSchemaVersion) return;
  if (v == 0) db_->Script("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
  for (; v < kSchemaVersion; ++v) db_->Script(InDialect(kMigrations[v], db_->IsPostgres()));
  db_->Script("DELETE FROM schema_version");
  db_->Script("INSERT INTO schema_version (version) VALUES (" + std::to_string(kSchemaVersion) + ")");
  tx.Commit();
}

int Registry::SchemaVersion() const { return ReadVersion(*db_); }

namespace {

// A job of this unit's, plan and data that failed before is done now (a
// rerun that fitted): its failure is no longer the unit's news.
void ClearFailuresOf(Database& db, const SpecRecord& r) {
  for (const std::string& data : r.data_files)
    db.Query("DELETE FROM failed_jobs WHERE serial = ? AND plan = ? AND data = ?", {r.serial, r.plan, data});
}

}  // namespace

AddResult Registry::Add(const SpecRecord& r, const std::string& added_utc) {
  WriteTransaction tx(*db_);
  // The unit first: a spec added again with a lot (--lot) sets the lot of a
  // unit that had none, and one naming another lot is refused, never dropped.
  const int64_t unit = UnitId(*db_, r);
  ClearFailuresOf(*db_, r);
  const auto same = db_->Query("SELECT id FROM calibrations WHERE spec_sha256 = ?", {r.sha256});
  if (!same.empty()) {
    tx.Commit();
    ++g_changes_committed;  // the unit's lot may have been set
    return {AddOutcome::kSameSpec, IntOf(same[0][0])};
  }
  const auto same_data =
      db_->Query("SELECT id FROM calibrations WHERE unit_id = ? AND data_sha256 = ?", {unit, r.data_sha256});
  if (!same_data.empty()) {
    tx.Commit();
    ++g_changes_committed;
    return {AddOutcome::kSameData, IntOf(same_data[0][0])};
  }
  // One log is one unit's: the same data under another serial is a spec
  // copied and its serial edited (a lot's statistics would count one run
  // twice). Refused; the transaction, the new unit row with it, rolls back.
  const auto other_unit = db_->Query("SELECT u.serial FROM calibrations c JOIN units u ON u.id = c.unit_id "
                                     "WHERE c.data_sha256 = ? AND c.unit_id <> ?",
                                     {r.data_sha256, unit});
  if (!other_unit.empty())
    throw Error(r.path, 0,
                "its data (SHA-256 " + r.data_sha256.substr(0, 16) + "...) is already registered as a calibration of " +
                    "unit " + QuotedField(TextOf(other_unit[0][0])) + ", not " + QuotedField(r.serial) +
                    ": one log under two serials (a spec copied and its serial edited?); nothing added");
  const int64_t id = db_->Insert(
      "INSERT INTO calibrations (unit_id, test_date, test_date_source, plan, plan_sha256, data_sha256, "
      "gyrocal_version, spec_sha256, spec_file, spec, added_utc) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
      {unit, r.test_date, r.test_date_source, r.plan, TextOrNull(r.plan_sha256), r.data_sha256, r.gyrocal_version,
       r.sha256, r.path, Blob{r.bytes}, added_utc});
  InsertParameters(*db_, id, r);
  tx.Commit();
  ++g_changes_committed;
  return {AddOutcome::kAdded, id};
}

int64_t Registry::ChangesCommitted() { return g_changes_committed; }

std::optional<Registry::Unit> Registry::UnitOf(const std::string& serial, const std::string& model) const {
  const auto found =
      db_->Query("SELECT sensor, coalesce(lot, '') FROM units WHERE serial = ? AND model = ?", {serial, model});
  if (found.empty()) return std::nullopt;
  return Unit{TextOf(found[0][0]), TextOf(found[0][1])};
}

void RefuseConflicts(const std::vector<SpecRecord>& records, const Registry* registry) {
  struct Known {
    Registry::Unit unit;
    std::string by;  // the spec that gave it, "" for the registry
  };
  std::map<std::pair<std::string, std::string>, Known> units;
  for (const SpecRecord& r : records) {
    auto it = units.find({r.serial, r.model});
    if (it == units.end()) {
      const std::optional<Registry::Unit> u = registry ? registry->UnitOf(r.serial, r.model) : std::nullopt;
      it = units.emplace(std::make_pair(r.serial, r.model), u ? Known{*u, ""} : Known{{r.sensor, r.lot}, r.path}).first;
    }
    Known& k = it->second;
    const std::string refusal = UnitRefusal(k.unit.sensor, k.unit.lot, k.by, r);
    if (!refusal.empty()) throw Error(r.path, 0, refusal);
    if (k.unit.lot.empty() && !r.lot.empty()) k.unit.lot = r.lot, k.by = r.path;
  }
}

std::vector<AddResult> AddSpecs(const std::string& url, const std::vector<SpecRecord>& records,
                                const std::string& added_utc,
                                const std::function<void(const SpecRecord&, const AddResult&)>& added) {
  RefuseConflicts(records, nullptr);  // among themselves, before a new registry is made
  Registry registry(url, true);
  RefuseConflicts(records, &registry);
  std::vector<AddResult> out;
  for (const SpecRecord& r : records) {
    try {
      out.push_back(registry.Add(r, added_utc));
    } catch (const Error& e) {
      if (out.empty()) throw;
      // Past the check (another writer registered the unit meanwhile, or
      // the disk is full): the specs before this one are in, each its own
      // transaction.
      const size_t after = records.size() - out.size() - 1;
      throw Error(e.file(), e.line(),
                  e.problem() + "; not added" +
                      (after ? ", nor the " + std::to_string(after) + " spec" + (after > 1 ? "s" : "") + " after it" : "") +
                      (out.size() == 1 ? "; the one before it is" : "; the " + std::to_string(out.size()) + " before it are") +
                      " in the registry (above)");
    }
    added(r, out.back());
  }
  return out;
}

void Registry::RecordFailure(const FailedJob& j) {
  WriteTransaction tx(*db_);
  db_->Query("INSERT INTO failed_jobs (serial, lot, plan, data, error, time_utc) VALUES (?, ?, ?, ?, ?, ?) "
             "ON CONFLICT DO NOTHING",
             {j.serial, TextOrNull(j.lot), j.plan, j.data, j.error, j.time_utc});
  tx.Commit();
  ++g_changes_committed;
}

std::vector<FailedJob> Registry::Failures() const {
  std::vector<FailedJob> out;
  for (const Row& r : db_->Query("SELECT serial, coalesce(lot, ''), plan, data, error, time_utc FROM failed_jobs ORDER BY id"))
    out.push_back({TextOf(r[0]), TextOf(r[1]), TextOf(r[2]), TextOf(r[3]), TextOf(r[4]), TextOf(r[5])});
  return out;
}

std::vector<CalibrationRow> Registry::Calibrations(const std::string& lot, const std::string& serial,
                                                   const std::optional<std::string>& model) const {
  std::vector<CalibrationRow> out;
  for (const Row& r : db_->Query(std::string("SELECT ") + kCalibrationColumns +
                                     " FROM calibrations c JOIN units u ON u.id = c.unit_id"
                                     " WHERE (? = '' OR u.lot = ?) AND (? = '' OR u.serial = ?)"
                                     " AND (? = 0 OR u.model = ?) ORDER BY c.test_date, c.id",
                                 {lot, lot, serial, serial, int64_t{model.has_value()}, model.value_or("")}))
    out.push_back(CalibrationOf(r));
  return out;
}

namespace {

// c is the latest calibration of its unit u.
const char* const kIsLatest =
    " c.id = (SELECT c2.id FROM calibrations c2 WHERE c2.unit_id = u.id ORDER BY c2.test_date DESC, c2.id DESC LIMIT 1)";

}  // namespace

std::vector<CalibrationRow> Registry::LatestOfLot(const std::string& lot) const {
  std::vector<CalibrationRow> out;
  for (const Row& r :
       db_->Query(std::string("SELECT ") + kCalibrationColumns +
                      " FROM calibrations c JOIN units u ON u.id = c.unit_id WHERE u.lot = ? AND" + kIsLatest +
                      " ORDER BY u.serial, u.model",
                  {lot}))
    out.push_back(CalibrationOf(r));
  return out;
}

Registry::Snapshot::Snapshot(const Registry& registry) : db_(*registry.db_) { db_.BeginRead(); }
Registry::Snapshot::~Snapshot() {
  try {
    db_.EndRead();
  } catch (...) {
  }
}

std::vector<ParameterRow> Registry::Parameters(int64_t calibration_id) const {
  std::vector<ParameterRow> out;
  for (const Row& r : db_->Query("SELECT name, value, sigma, state, unit FROM parameters WHERE calibration_id = ? "
                                 "ORDER BY position",
                                 {calibration_id})) {
    const auto real = [](const Value& v) { return IsNull(v) ? std::nullopt : std::optional<double>(RealOf(v)); };
    out.push_back({TextOf(r[0]), real(r[1]), real(r[2]), ParseParamState(TextOf(r[3])), TextOf(r[4])});
  }
  return out;
}

std::vector<Registry::ParameterPoint> Registry::ParameterSeries(const std::string& name, const std::string& lot) const {
  std::vector<ParameterPoint> out;
  const auto real = [](const Value& v) { return IsNull(v) ? std::nullopt : std::optional<double>(RealOf(v)); };
  for (const Row& r : db_->Query("SELECT u.serial, c.test_date, c.id, p.value, p.sigma, p.state, p.unit, u.model "
                                 "FROM parameters p "
                                 "JOIN calibrations c ON c.id = p.calibration_id JOIN units u ON u.id = c.unit_id "
                                 "WHERE p.name = ? AND (? = '' OR u.lot = ?) ORDER BY c.test_date, c.id",
                                 {name, lot, lot}))
    out.push_back({TextOf(r[0]), TextOf(r[1]), IntOf(r[2]),
                   {name, real(r[3]), real(r[4]), ParseParamState(TextOf(r[5])), TextOf(r[6])}, TextOf(r[7])});
  return out;
}

std::string Registry::SpecBytes(int64_t calibration_id) const {
  const auto rows = db_->Query("SELECT spec FROM calibrations WHERE id = ?", {calibration_id});
  if (rows.empty()) throw Error(db_->name(), 0, "no calibration #" + std::to_string(calibration_id));
  return db_->BytesOf(rows[0][0]);
}

namespace {

Value Finite(double x) { return std::isfinite(x) ? Value{x} : Value{}; }
double OrInfinity(const Value& v, double inf) { return IsNull(v) ? inf : RealOf(v); }

Verdict VerdictOf(const std::string& text) {
  for (Verdict v : {Verdict::kPass, Verdict::kFail, Verdict::kInconclusive})
    if (text == VerdictName(v)) return v;
  throw Error("the fleet database holds an unknown verdict '" + text + "'");
}

}  // namespace

void Registry::RecordAcceptances(const std::vector<AcceptanceRecord>& records) {
  WriteTransaction tx(*db_);
  for (const AcceptanceRecord& a : records) {
    db_->Query("DELETE FROM acceptance_results WHERE calibration_id = ? AND limits_sha256 = ?",
               {a.calibration_id, a.limits_sha256});
    db_->Query("INSERT INTO acceptance (calibration_id, limits_sha256, rule, coverage_k, verdict, judged_utc, "
               "gyrocal_version, reason) VALUES (?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT (calibration_id, limits_sha256) "
               "DO UPDATE SET rule = excluded.rule, coverage_k = excluded.coverage_k, verdict = excluded.verdict, "
               "judged_utc = excluded.judged_utc, gyrocal_version = excluded.gyrocal_version, "
               "reason = excluded.reason",
               {a.calibration_id, a.limits_sha256, a.rule, a.coverage_k, std::string(VerdictName(a.result.overall)),
                a.judged_utc, a.gyrocal_version, TextOrNull(a.result.overall_reason)});
    int64_t position = 0;
    for (const LimitResult& r : a.result.results)
      db_->Query("INSERT INTO acceptance_results (calibration_id, limits_sha256, position, key, limit_text, lo, hi, "
                 "determined, value, verdict) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                 {a.calibration_id, a.limits_sha256, position++, r.limit.key, r.limit.text, Finite(r.limit.lo),
                  Finite(r.limit.hi), int64_t{r.determined}, r.determined ? Value{r.value} : Value{},
                  std::string(VerdictName(r.verdict))});
  }
  tx.Commit();
  if (!records.empty()) ++g_changes_committed;
}

std::map<int64_t, Acceptance> Registry::RecordedAcceptances(const std::string& limits_sha256,
                                                           const std::string& gyrocal_version) const {
  std::map<int64_t, Acceptance> out;
  for (const Row& r : db_->Query(
           "SELECT a.calibration_id, a.verdict, r.key, r.limit_text, r.lo, r.hi, r.determined, r.value, r.verdict, "
           "coalesce(a.reason, '') "
           "FROM acceptance a JOIN acceptance_results r ON r.calibration_id = a.calibration_id AND "
           "r.limits_sha256 = a.limits_sha256 WHERE a.limits_sha256 = ? AND a.gyrocal_version = ? "
           "ORDER BY a.calibration_id, r.position",
           {limits_sha256, gyrocal_version})) {
    Acceptance& a = out[IntOf(r[0])];
    a.overall = VerdictOf(TextOf(r[1]));
    a.overall_reason = TextOf(r[9]);
    LimitResult x;
    x.limit.key = TextOf(r[2]);
    x.limit.text = TextOf(r[3]);
    x.limit.lo = OrInfinity(r[4], -INFINITY);
    x.limit.hi = OrInfinity(r[5], INFINITY);
    x.determined = IntOf(r[6]) != 0;
    x.value = IsNull(r[7]) ? 0.0 : RealOf(r[7]);
    x.verdict = VerdictOf(TextOf(r[8]));
    a.results.push_back(x);
  }
  return out;
}

}  // namespace gyrocal::fleet
