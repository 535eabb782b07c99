// gyrocal fleet chart --db D --parameter P [--lot L] [--out chart.html] [--format table|json]
#include <cstdio>
#include <iostream>
#include <string>

#include "cli.h"
#include "fleet/lot.h"
#include "fleet/spec_record.h"
#include "fleet_commands.h"
#include "io/atomic_file.h"

namespace gyrocal::cli {

namespace {

// The point's unit: its serial, and its model where another unit has the serial.
std::string UnitOf(const fleet::ParameterChart& c, size_t i) {
  const auto& p = c.points[i];
  for (const auto& q : c.points)
    if (q.serial == p.serial && q.model != p.model) return p.serial + " (model " + (p.model.empty() ? "-" : p.model) + ")";
  return p.serial;
}

}  // namespace

int RunFleetChart(int argc, char** argv) {
  po::options_description desc("options");
  std::string db, parameter, lot, out, format = "table";
  desc.add_options()
      ("db", po::value(&db)->required(), "the registry: sqlite:PATH or postgresql://...")
      ("parameter", po::value(&parameter)->required(), "a parameter's name (bias_deg_h, x.eps_K_ppm)")
      ("lot", po::value(&lot), "this lot's calibrations only")
      ("out", po::value(&out), "write both charts (SVG) in an HTML page here")
      ("format", po::value(&format), "table or json");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal fleet chart --db D --parameter P [--lot L] [--out chart.html] [--format table|json]",
                    desc, &vm))
    return 0;
  if (format != "table" && format != "json") BadOptionValue("--format", format, "table or json");
  RefuseEmptyValues(vm, {"lot"});
  RefuseOutputsOverDatabase(db, vm);
  const fleet::Registry registry(db, false);
  const fleet::ParameterChart c = fleet::ChartOfParameter(registry, parameter, lot);
  if (!out.empty()) {
    WriteFileAtomic(out, ChartPage(c));
    SayWritten("gyrocal: wrote %s\n", out.c_str());
  }
  if (format == "json") {
    std::cout << fleet::ChartToJson(c).dump(2) << "\n";
    return 0;
  }
  const fleet::ControlChart& k = c.chart;
  std::printf("%s: %zu values, center %.6g, sigma %.3g (moving range); Shewhart [%.6g, %.6g]\n", c.name.c_str(),
              c.points.size(), k.center, k.sigma, k.ShewhartLo(), k.ShewhartHi());
  if (k.constant) std::printf("every value equal (sigma 0): no control limits, no point outside\n");
  for (size_t i : k.shewhart_outside)
    std::printf("outside the Shewhart limits: %s %s\n", UnitOf(c, i).c_str(), c.points[i].test_date.c_str());
  for (size_t i : k.ewma_outside)
    std::printf("outside the EWMA limits: %s %s\n", UnitOf(c, i).c_str(), c.points[i].test_date.c_str());
  for (size_t i : k.cusum_outside)
    std::printf("past the CUSUM's decision interval (h %g sigma): %s %s\n", k.cusum_h, UnitOf(c, i).c_str(),
                c.points[i].test_date.c_str());
  return 0;
}

}  // namespace gyrocal::cli
