#include "io/simulate_csv.h"

#include "calib/triad.h"
#include "io/csv.h"
#include "io/number.h"

namespace gyrocal {

SimulatedCsv::SimulatedCsv(const std::string& out_path, const std::string& provenance_comment, OutputKind output,
                           int gyros, bool chamber)
    : out_(out_path), gyros_(gyros), chamber_(chamber) {
  buf_.reserve(1 << 21);
  if (!provenance_comment.empty()) buf_ += "# " + provenance_comment + "\n";
  buf_ += "time_s,station";
  const std::string column = InfoOf(output).column;
  if (gyros == 1)
    buf_ += "," + column;
  else
    for (int i = 0; i < gyros; ++i) buf_ += "," + AxisColumn(column, kTriadAxisNames[i]);
  buf_ += chamber ? ",temp_C,temp_chamber_C\n" : ",temp_C\n";
}

void SimulatedCsv::Row(double t_s, const std::string& station, const double* output, double temp_C,
                       double chamber_C) {
  AppendDouble(&buf_, t_s);
  buf_ += ',';
  buf_ += station;
  for (int i = 0; i < gyros_; ++i) {
    buf_ += ',';
    AppendDouble(&buf_, output[i]);
  }
  buf_ += ',';
  AppendDouble(&buf_, temp_C);
  if (chamber_) {
    buf_ += ',';
    AppendDouble(&buf_, chamber_C);
  }
  buf_ += '\n';
  if (buf_.size() > (1 << 20)) {
    out_.Write(buf_);
    buf_.clear();
  }
}

void SimulatedCsv::Commit() {
  out_.Write(buf_);
  buf_.clear();
  out_.Commit();
}

}  // namespace gyrocal
