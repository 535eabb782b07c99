// log_import.h: lab logs (io/raw_log.h) cut into a plan's stations
// (calib/segmentation.h) and written as gyrocal's canonical CSV, with a
// station column that fit, allan and compensate read as it is.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "calib/plan.h"
#include "calib/segmentation.h"
#include "calib/spec_sections.h"
#include "io/raw_log.h"

namespace gyrocal {

struct ImportedStation {
  int station = 0;   // plan index
  size_t log = 0;    // which input
  int64_t begin = 0, end = 0;  // block indices in that log (RawLog::blocks)
  double t_start_s = 0, t_end_s = 0;
  int64_t samples = 0, missing = 0;
  double table_rate_deg_s = NAN;  // measured mean (NaN without one)
  double temp_C = NAN;            // mean (NaN without one)
};

struct UnmatchedPlateau {
  size_t log = 0;
  Plateau plateau;
};

struct ImportResult {
  std::vector<RawLog> logs;  // the logs' blocks (the rows stay in the files)
  std::vector<ColumnMapping> mapping;  // how they were read, for reading them again
  LogSyntax syntax;
  std::vector<ImportedStation> stations;  // in plan order
  std::vector<UnmatchedPlateau> unmatched;
  std::vector<UnmatchedPlateau> plateaus;  // every plateau found (station -1: matched none)
  std::vector<double> time_offset_s;      // added to each log's times so that they follow each other
  std::vector<std::string> sha256;        // of each log
  bool other_way = false;      // a log's plateaus match the plan better with the rates negated
  bool of_table_rate = true;   // the plateaus were of the table rate (else of the gyro output)
};

// Reads the logs in plan order and finds every plan station in them, each
// exactly once: by the log's station column when it has one, else from the
// plateaus of the measured table rate (or of the gyro output without one),
// matched by commanded rate (and setpoint where the plan holds several).
// Throws Error naming the station that was not found, with the plateaus
// that were (start, end, mean rate).
ImportResult ImportLogs(const Plan& plan, const std::vector<std::string>& paths,
                        const std::vector<ColumnMapping>& mapping, const LogSyntax& syntax);

// What the canonical file is made from and how: the logs (with SHA-256),
// the column map, the output's scale and the syntax read.
ImportRecord ImportRecordOf(const ImportResult& result);
// The same from its parts: the logs, the map they were read with (a
// triad's three columns or one gyro's), the delimiter as read, the decimal
// mark and the header's line.
ImportRecord ImportRecordOfLogs(std::vector<ImportRecord::RawFile> raw, const std::vector<ColumnMapping>& mapping,
                                char delimiter, char decimal, int64_t header_line);
// The comment line that carries it in the canonical file (without "# "),
// and the record read back from such a line (nullopt for another comment).
std::string ImportRecordComment(const ImportRecord& record);
std::optional<ImportRecord> ImportRecordFromComment(const std::string& comment);

// The canonical CSV of the stations: time_s, station, the output column,
// then temp_C and table_rate_deg_s where the logs have them, after the
// provenance comment and the import record's. Reads the logs
// again, streaming (pieces of piece_bytes of a log on two threads, a log
// with an encoder angle in one stream), and hands the text to `write` in
// file order. The fields are copied as the logs wrote them; the time is in
// s (moved on where a log's clock starts again).
void WriteCanonicalCsv(const Plan& plan, const ImportResult& result, const std::string& provenance_comment,
                       const std::function<void(std::string_view)>& write, int64_t piece_bytes = int64_t{4} << 20);
// The same, whole (for small logs and tests).
std::string CanonicalCsv(const Plan& plan, const ImportResult& result, const std::string& provenance_comment);

}  // namespace gyrocal
