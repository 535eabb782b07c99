// triad_import.h: a triad's lab log (time and three gyro columns, as an IMU
// logs them) cut into a triad plan's stations and written as the canonical
// triad CSV: time_s, station, rate_x_deg_s, rate_y_deg_s, rate_z_deg_s, and
// temp_C where the log has one.
//
// Without a station column, the stations are found as plateaus of the
// largest of the three gyro rates (signed; 0 at rest), matched in order to
// the largest rate the plan puts on a gyro (calib/segmentation.h): a
// rotation about X or Y is found as one about Z is, without an encoder. The
// log's sign convention is then checked gyro by gyro against the rates the
// plan puts on it; a log that matches the plan only with a gyro's sign
// turned is refused, naming the gyro.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

#include "calib/plan.h"
#include "calib/saturation.h"
#include "calib/segmentation.h"
#include "calib/spec_sections.h"
#include "io/raw_log.h"

namespace gyrocal {

struct TriadImportedStation {
  int station = 0;
  int64_t begin = 0, end = 0;  // rows [begin, end) of the log
  double t_start_s = 0, t_end_s = 0;
  Eigen::Vector3d mean_deg_s = Eigen::Vector3d::Zero();  // the three gyros' mean rates
};

struct TriadImportResult {
  std::string path;
  int64_t rows = 0;
  bool by_station_column = false;
  std::vector<TriadImportedStation> stations;  // in plan order
  std::vector<Plateau> plateaus;               // every plateau found
  // The log's rows in canonical units (s, deg/s, degC; no temperature: empty).
  std::vector<double> rows_t_s, rows_temp_C;
  std::array<std::vector<double>, 3> rows_rate_deg_s;
  ImportRecord record;  // the raw log's SHA-256, the column map, any --scale, the syntax read
  std::vector<SaturationRun> saturation;  // the stations' clipped samples, per column (calib/saturation.h)
};

// Reads the log with the single gyro's reader (io/raw_log.h RawLogReader,
// LogGyros::kTriad: its syntax and checks), in memory (40 bytes a row),
// finds the stations and checks the columns and signs. Throws Error naming
// the file: a missing column, a bad field (and line), a time column in another unit than its name says (naming the
// likely one), a station no plateau matches (with the plateaus found), two
// gyros' columns exchanged (naming the exchange and the --columns map that
// undoes it), or a gyro whose sign is the opposite of every rate the plan
// puts on it (naming the gyro and the --columns negation that fixes it).
// Saturated stations are found (not refused: fit refuses them).
TriadImportResult ImportTriadLog(const Plan& triad_plan, const std::string& path,
                                 const std::vector<ColumnMapping>& mapping, const LogSyntax& syntax);

// The canonical triad CSV of the stations found.
std::string TriadCanonicalCsv(const Plan& triad_plan, const TriadImportResult& result,
                              const std::string& provenance_comment);

// One line per station: its rows, times and the three mean rates; a
// WARNING line for each saturated station and column.
std::string TriadImportSummaryText(const Plan& triad_plan, const TriadImportResult& result);

}  // namespace gyrocal
