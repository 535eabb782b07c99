// registry.h: the fleet registry (docs/fleet.md): every unit, calibration
// and parameter in one database, its schema versioned and migrated on open.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calib/accept.h"
#include "fleet/spec_record.h"

namespace gyrocal::fleet {

// The schema this build writes; a database of an older one is migrated on
// open, one of a newer one refused.
inline constexpr int kSchemaVersion = 2;

// --db: sqlite:PATH (or a bare PATH), or postgresql://[user@]host[:port]/db
// (libpq's URI, ?host=/socket/dir and the like included). Throws Error for
// another scheme.
struct DbUrl {
  bool postgres = false;
  std::string target;  // the SQLite file, or the URL for libpq
};
DbUrl ParseDbUrl(const std::string& url);
// Throws Error, before anything opens it, for a --db that cannot be a fleet
// database: an existing file without SQLite's header (empty included), a
// device, FIFO or folder, ":memory:". A missing file passes (add makes it).
void RefuseNonDatabase(const std::string& url);

enum class AddOutcome { kAdded, kSameSpec, kSameData };
struct AddResult {
  AddOutcome outcome = AddOutcome::kAdded;
  int64_t calibration_id = 0;  // the new row, or the one already there
};

struct CalibrationRow {
  int64_t id = 0;
  std::string serial, model, lot, sensor, test_date, test_date_source, plan, plan_sha256, data_sha256,
      spec_sha256, spec_file, gyrocal_version, added_utc;
  int64_t parameters = 0;  // how many parameter rows it has (all or none: one transaction)
};

struct FailedJob {
  std::string serial, lot, plan, data, error, time_utc;
};

class Database;
class Registry;

// Throws Error for the first record the registry (none: only the records
// before it) could not take: a unit of another sensor, or in another lot.
void RefuseConflicts(const std::vector<SpecRecord>& records, const Registry* registry);

// fleet add: every record checked against the others and the registry
// (made when new) before the first is added, then each added in its own
// transaction, `added` told of each. A refusal found before the first add
// leaves the registry as it was; one found later (another writer
// registered the unit meanwhile) says which specs are in.
std::vector<AddResult> AddSpecs(const std::string& url, const std::vector<SpecRecord>& records,
                                const std::string& added_utc,
                                const std::function<void(const SpecRecord&, const AddResult&)>& added);

class Registry {
 public:
  // create: make the database when the file does not exist (add); else a
  // missing file is refused (list, history, lot). An existing file must be
  // an SQLite database (its header): a device, FIFO, folder, an empty or
  // other file, and ":memory:" are refused before SQLite opens anything. A PostgreSQL database
  // must exist on its server; its tables are made when missing.
  Registry(const std::string& url, bool create);
  ~Registry();

  int SchemaVersion() const;
  // One transaction: the unit (made, or its lot set), the calibration and
  // its parameters, or nothing. The same spec bytes (SHA-256) are the row
  // already there; so is another spec of the same unit from the same data
  // files (a refit of one test, or a job run twice). Throws Error when the
  // unit is registered in another lot.
  AddResult Add(const SpecRecord& r, const std::string& added_utc);
  // A registered unit's sensor and lot ("": none yet).
  struct Unit {
    std::string sensor, lot;
  };
  std::optional<Unit> UnitOf(const std::string& serial, const std::string& model) const;
  // How many changes to any registry's rows (an add, a failed job, a lot's
  // acceptances) this process has committed: a refusal that finds it
  // unchanged says nothing was written.
  static int64_t ChangesCommitted();
  void RecordFailure(const FailedJob& job);
  std::vector<FailedJob> Failures() const;

  // Calibrations by test date (then id), of a lot and/or a serial (empty:
  // any), and of one model (none: any).
  std::vector<CalibrationRow> Calibrations(const std::string& lot, const std::string& serial,
                                           const std::optional<std::string>& model = std::nullopt) const;
  // Each unit's latest calibration in the lot.
  std::vector<CalibrationRow> LatestOfLot(const std::string& lot) const;
  // The reads of a scope from one snapshot, in one read transaction: a lot
  // of thousands of units is read under one lock, not a lock a query, and
  // a writer adding meanwhile never shows half its calibrations.
  class Snapshot {
   public:
    explicit Snapshot(const Registry& registry);
    ~Snapshot();
    Snapshot(const Snapshot&) = delete;
    Snapshot& operator=(const Snapshot&) = delete;

   private:
    Database& db_;
  };
  std::vector<ParameterRow> Parameters(int64_t calibration_id) const;
  // One parameter across every calibration (of a lot, or all: empty), by
  // test date then id.
  struct ParameterPoint {
    std::string serial, test_date;
    int64_t calibration_id = 0;
    ParameterRow parameter;
    std::string model;  // with serial, the unit
  };
  std::vector<ParameterPoint> ParameterSeries(const std::string& name, const std::string& lot) const;
  std::string SpecBytes(int64_t calibration_id) const;
  // Acceptance results of calibrations against a limits file (by its
  // SHA-256): the verdict and each limit's row (key, limit, value,
  // verdict), each replaced when judged again; all in one transaction.
  struct AcceptanceRecord {
    int64_t calibration_id = 0;
    std::string limits_sha256, rule;
    double coverage_k = 2;
    Acceptance result;
    std::string judged_utc, gyrocal_version;
  };
  void RecordAcceptances(const std::vector<AcceptanceRecord>& records);
  // The results recorded against a limits file by this gyrocal version,
  // by calibration: what a spec would be judged again to (a spec's bytes
  // never change). Each limit's row holds its key, text, bounds, whether
  // determined, the value and the verdict.
  std::map<int64_t, Acceptance> RecordedAcceptances(const std::string& limits_sha256,
                                                    const std::string& gyrocal_version) const;

 private:
  void Migrate();
  void CreateSqlite(const std::string& path);
  std::unique_ptr<Database> db_;
};

}  // namespace gyrocal::fleet
