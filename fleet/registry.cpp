#include "fleet/registry.h"

#include <sys/stat.h>

#include "calib/error.h"
#include "fleet/sqlite_db.h"

namespace gyrocal::fleet {

namespace {

// kMigrations[v] takes a database from schema v to v + 1. Append only: a
// released step is never edited.
const char* const kMigrations[] = {
    // 0 -> 1
    R"sql(
CREATE TABLE units (
  id INTEGER PRIMARY KEY,
  serial TEXT NOT NULL,
  model TEXT NOT NULL,
  lot TEXT,
  sensor TEXT NOT NULL CHECK (sensor IN ('gyro', 'triad', 'imu')),
  UNIQUE (serial, model));
CREATE TABLE calibrations (
  id INTEGER PRIMARY KEY,
  unit_id INTEGER NOT NULL REFERENCES units(id),
  test_date TEXT NOT NULL,
  test_date_source TEXT,
  plan TEXT,
  plan_sha256 TEXT,
  data_sha256 TEXT NOT NULL,
  gyrocal_version TEXT,
  spec_sha256 TEXT NOT NULL UNIQUE,
  spec_file TEXT,
  spec BLOB NOT NULL,
  added_utc TEXT NOT NULL,
  UNIQUE (unit_id, data_sha256));
CREATE TABLE parameters (
  calibration_id INTEGER NOT NULL REFERENCES calibrations(id),
  name TEXT NOT NULL,
  value REAL,
  sigma REAL,
  state TEXT NOT NULL CHECK (state IN ('value', 'not_significant', 'undetermined', 'fixed')),
  unit TEXT NOT NULL,
  PRIMARY KEY (calibration_id, name));
CREATE TABLE acceptance (
  calibration_id INTEGER NOT NULL REFERENCES calibrations(id),
  limits_sha256 TEXT NOT NULL,
  rule TEXT NOT NULL,
  coverage_k REAL NOT NULL,
  verdict TEXT NOT NULL CHECK (verdict IN ('PASS', 'FAIL', 'INCONCLUSIVE')),
  judged_utc TEXT NOT NULL,
  PRIMARY KEY (calibration_id, limits_sha256));
CREATE TABLE failed_jobs (
  id INTEGER PRIMARY KEY,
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
};
static_assert(sizeof kMigrations / sizeof kMigrations[0] == kSchemaVersion, "one migration per schema version");

int ReadVersion(const SqliteDb& db) {
  Statement exists(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'schema_version'");
  exists.Step();
  if (exists.Int(0) == 0) return 0;
  Statement v(db, "SELECT version FROM schema_version");
  return v.Step() ? static_cast<int>(v.Int(0)) : 0;
}

const char* const kCalibrationColumns =
    "c.id, u.serial, u.model, coalesce(u.lot, ''), u.sensor, c.test_date, coalesce(c.test_date_source, ''), "
    "coalesce(c.plan, ''), coalesce(c.plan_sha256, ''), c.data_sha256, c.spec_sha256, coalesce(c.spec_file, ''), "
    "coalesce(c.gyrocal_version, ''), c.added_utc, "
    "(SELECT count(*) FROM parameters p WHERE p.calibration_id = c.id)";

CalibrationRow CalibrationOf(const Statement& s) {
  CalibrationRow r;
  r.id = s.Int(0);
  std::string* texts[] = {&r.serial, &r.model, &r.lot, &r.sensor, &r.test_date, &r.test_date_source, &r.plan,
                          &r.plan_sha256, &r.data_sha256, &r.spec_sha256, &r.spec_file, &r.gyrocal_version,
                          &r.added_utc};
  for (int i = 0; i < 13; ++i) *texts[i] = s.Text(i + 1);
  r.parameters = s.Int(14);
  return r;
}

// The unit's id, made when new; its lot set when it had none. A unit
// belongs to one lot: another is refused.
int64_t UnitId(SqliteDb& db, const SpecRecord& r) {
  Statement find(db, "SELECT id, coalesce(lot, ''), sensor FROM units WHERE serial = ? AND model = ?");
  find.Bind(1, r.serial).Bind(2, r.model);
  if (!find.Step()) {
    Statement add(db, "INSERT INTO units (serial, model, lot, sensor) VALUES (?, ?, ?, ?)");
    add.Bind(1, r.serial).Bind(2, r.model).Bind(4, r.sensor);
    if (r.lot.empty()) add.BindNull(3);
    else add.Bind(3, r.lot);
    add.Step();
    return db.LastInsertId();
  }
  const int64_t id = find.Int(0);
  const std::string lot = find.Text(1), sensor = find.Text(2);
  if (sensor != r.sensor)
    throw Error(r.path, 0, "unit " + QuotedField(r.serial) + " is registered as a " + sensor + ", this spec is a " +
                               r.sensor + "'s; nothing added");
  if (!r.lot.empty() && !lot.empty() && lot != r.lot)
    throw Error(r.path, 0, "unit " + QuotedField(r.serial) + " is registered in lot " + QuotedField(lot) +
                               ", not " + QuotedField(r.lot) + "; nothing added");
  if (lot.empty() && !r.lot.empty()) {
    Statement set(db, "UPDATE units SET lot = ? WHERE id = ?");
    set.Bind(1, r.lot).Bind(2, id);
    set.Step();
  }
  return id;
}

void InsertParameters(SqliteDb& db, int64_t calibration_id, const SpecRecord& r) {
  Statement add(db, "INSERT INTO parameters (calibration_id, name, value, sigma, state, unit) VALUES (?, ?, ?, ?, ?, ?)");
  for (const ParameterRow& p : r.parameters) {
    add.Bind(1, calibration_id).Bind(2, p.name).Bind(3, p.value).Bind(4, p.sigma);
    add.Bind(5, std::string(ParamStateName(p.state))).Bind(6, p.unit);
    add.Step();
    add.Reset();
  }
}

}  // namespace

std::string SqlitePathOfUrl(const std::string& url) {
  if (url.rfind("postgresql://", 0) == 0 || url.rfind("postgres://", 0) == 0)
    throw Error(url, 0, "a PostgreSQL registry is not implemented in this build: use sqlite:PATH");
  if (url.rfind("sqlite:", 0) == 0) {
    std::string path = url.substr(7);
    if (path.rfind("//", 0) == 0) path = path.substr(2);  // sqlite://PATH
    if (path.empty()) throw Error(url, 0, "the --db URL names no file (sqlite:PATH)");
    return path;
  }
  if (url.find("://") != std::string::npos)
    throw Error(url, 0, "unknown database URL: use sqlite:PATH");
  if (url.empty()) throw Error("--db is empty (sqlite:PATH)");
  return url;
}

Registry::Registry(const std::string& url, bool create) {
  const std::string path = SqlitePathOfUrl(url);
  struct stat st;
  if (!create && ::stat(path.c_str(), &st) != 0) throw Error(path, 0, "no such fleet database (gyrocal fleet add makes one)");
  db_ = std::make_unique<SqliteDb>(path);
  Migrate();
}

Registry::~Registry() = default;

void Registry::Migrate() {
  if (ReadVersion(*db_) == kSchemaVersion) return;  // the common case: no lock taken
  WriteTransaction tx(*db_);  // one opener migrates; the others wait, then see it done
  int v = ReadVersion(*db_);
  if (v > kSchemaVersion)
    throw Error(db_->path(), 0, "the fleet database has schema " + std::to_string(v) + ", newer than this gyrocal's (" +
                                    std::to_string(kSchemaVersion) + "): use a newer gyrocal");
  if (v == 0) db_->Exec("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
  for (; v < kSchemaVersion; ++v) db_->Exec(kMigrations[v]);
  db_->Exec("DELETE FROM schema_version");
  db_->Exec("INSERT INTO schema_version (version) VALUES (" + std::to_string(kSchemaVersion) + ")");
  tx.Commit();
}

int Registry::SchemaVersion() const { return ReadVersion(*db_); }

AddResult Registry::Add(const SpecRecord& r, const std::string& added_utc) {
  WriteTransaction tx(*db_);
  Statement same(*db_, "SELECT id FROM calibrations WHERE spec_sha256 = ?");
  same.Bind(1, r.sha256);
  if (same.Step()) return {AddOutcome::kSameSpec, same.Int(0)};
  const int64_t unit = UnitId(*db_, r);
  Statement same_data(*db_, "SELECT id FROM calibrations WHERE unit_id = ? AND data_sha256 = ?");
  same_data.Bind(1, unit).Bind(2, r.data_sha256);
  if (same_data.Step()) return {AddOutcome::kSameData, same_data.Int(0)};
  Statement add(*db_,
                "INSERT INTO calibrations (unit_id, test_date, test_date_source, plan, plan_sha256, data_sha256, "
                "gyrocal_version, spec_sha256, spec_file, spec, added_utc) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  add.Bind(1, unit).Bind(2, r.test_date).Bind(3, r.test_date_source).Bind(4, r.plan);
  if (r.plan_sha256.empty()) add.BindNull(5);
  else add.Bind(5, r.plan_sha256);
  add.Bind(6, r.data_sha256).Bind(7, r.gyrocal_version).Bind(8, r.sha256).Bind(9, r.path);
  add.BindBlob(10, r.bytes).Bind(11, added_utc);
  add.Step();
  const int64_t id = db_->LastInsertId();
  InsertParameters(*db_, id, r);
  tx.Commit();
  return {AddOutcome::kAdded, id};
}

void Registry::RecordFailure(const FailedJob& j) {
  WriteTransaction tx(*db_);
  Statement add(*db_, "INSERT OR IGNORE INTO failed_jobs (serial, lot, plan, data, error, time_utc) VALUES (?, ?, ?, ?, ?, ?)");
  add.Bind(1, j.serial).Bind(2, j.lot).Bind(3, j.plan).Bind(4, j.data).Bind(5, j.error).Bind(6, j.time_utc);
  add.Step();
  tx.Commit();
}

std::vector<FailedJob> Registry::Failures() const {
  Statement s(*db_, "SELECT serial, coalesce(lot, ''), plan, data, error, time_utc FROM failed_jobs ORDER BY id");
  std::vector<FailedJob> out;
  while (s.Step()) out.push_back({s.Text(0), s.Text(1), s.Text(2), s.Text(3), s.Text(4), s.Text(5)});
  return out;
}

std::vector<CalibrationRow> Registry::Calibrations(const std::string& lot, const std::string& serial) const {
  Statement s(*db_, std::string("SELECT ") + kCalibrationColumns +
                        " FROM calibrations c JOIN units u ON u.id = c.unit_id"
                        " WHERE (?1 = '' OR u.lot = ?1) AND (?2 = '' OR u.serial = ?2) ORDER BY c.test_date, c.id");
  s.Bind(1, lot).Bind(2, serial);
  std::vector<CalibrationRow> out;
  while (s.Step()) out.push_back(CalibrationOf(s));
  return out;
}

std::vector<CalibrationRow> Registry::LatestOfLot(const std::string& lot) const {
  Statement s(*db_, std::string("SELECT ") + kCalibrationColumns +
                        " FROM calibrations c JOIN units u ON u.id = c.unit_id WHERE u.lot = ?1 AND c.id = ("
                        "SELECT c2.id FROM calibrations c2 WHERE c2.unit_id = u.id ORDER BY c2.test_date DESC, c2.id DESC"
                        " LIMIT 1) ORDER BY u.serial, u.model");
  s.Bind(1, lot);
  std::vector<CalibrationRow> out;
  while (s.Step()) out.push_back(CalibrationOf(s));
  return out;
}

std::vector<ParameterRow> Registry::Parameters(int64_t calibration_id) const {
  Statement s(*db_, "SELECT name, value, sigma, state, unit FROM parameters WHERE calibration_id = ? ORDER BY rowid");
  s.Bind(1, calibration_id);
  std::vector<ParameterRow> out;
  while (s.Step()) out.push_back({s.Text(0), s.OptionalReal(1), s.OptionalReal(2), ParseParamState(s.Text(3)), s.Text(4)});
  return out;
}

std::string Registry::SpecBytes(int64_t calibration_id) const {
  Statement s(*db_, "SELECT spec FROM calibrations WHERE id = ?");
  s.Bind(1, calibration_id);
  if (!s.Step()) throw Error(db_->path(), 0, "no calibration #" + std::to_string(calibration_id));
  return s.Text(0);
}

void Registry::RecordAcceptance(int64_t calibration_id, const std::string& limits_sha256, const std::string& rule,
                                double coverage_k, const std::string& verdict, const std::string& judged_utc) {
  WriteTransaction tx(*db_);
  Statement s(*db_, "INSERT OR REPLACE INTO acceptance (calibration_id, limits_sha256, rule, coverage_k, verdict, "
                    "judged_utc) VALUES (?, ?, ?, ?, ?, ?)");
  s.Bind(1, calibration_id).Bind(2, limits_sha256).Bind(3, rule).Bind(4, std::optional<double>(coverage_k));
  s.Bind(5, verdict).Bind(6, judged_utc);
  s.Step();
  tx.Commit();
}

}  // namespace gyrocal::fleet
