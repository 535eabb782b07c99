#include "io/allan_table.h"

#include <utility>

#include "calib/error.h"
#include "calib/imu.h"
#include "calib/units.h"
#include "io/csv.h"
#include "io/number.h"

namespace gyrocal {

AllanTable ReadAllanTable(const std::string& path) {
  CsvReader r(path);
  const int t = r.Column("tau_s");
  int a = -1, l = -1, h = -1;
  double to_deg_h = 1;
  for (const GyroUnit u : {GyroUnit::kDegH, GyroUnit::kDegS, GyroUnit::kRadS}) {
    const std::string unit = GyroUnitSuffix(u);
    const double f = *DegHPerGyroUnit(u);
    if (r.Column("adev_" + unit) >= 0) {
      a = r.Column("adev_" + unit);
      l = r.Column("adev_lo_" + unit);
      h = r.Column("adev_hi_" + unit);
      to_deg_h = f;
    }
  }
  if (t < 0 || a < 0 || l < 0 || h < 0)
    throw Error(path, 1, "not a gyrocal allan table (needs tau_s, adev_<unit>, adev_lo_<unit>, adev_hi_<unit>)");
  AllanTable out;
  while (r.Next()) {
    out.tau.push_back(r.Number(t));
    out.adev.push_back(r.Number(a) * to_deg_h);
    out.lo.push_back(r.Number(l) * to_deg_h);
    out.hi.push_back(r.Number(h) * to_deg_h);
  }
  if (out.tau.empty()) throw Error(path, 0, "the Allan table has no rows");
  return out;
}

std::string AllanTableCsv(const std::vector<AllanTableRow>& rows, const std::string& unit) {
  std::string table =
      "tau_s,adev_" + unit + ",adev_lo_" + unit + ",adev_hi_" + unit + ",clusters,edf,noise_alpha\n";
  for (const auto& p : rows) {
    AppendDouble(&table, p.tau_s);
    table += ',';
    AppendDouble(&table, p.adev);
    table += ',';
    AppendDouble(&table, p.adev_lo);
    table += ',';
    AppendDouble(&table, p.adev_hi);
    table += ',' + std::to_string(p.clusters) + ',';
    AppendDouble(&table, p.edf);
    table += ',' + std::to_string(p.noise_alpha) + '\n';
  }
  return table;
}

}  // namespace gyrocal
