// triad_commands.h: the parts of `gyrocal fit` and `gyrocal compensate` for
// a triad (sensor: triad).
#pragma once

#include <string>
#include <vector>

#include "calib/plan.h"
#include "estimators/campaign.h"
#include "io/spec_io.h"

namespace gyrocal::cli {

struct TriadFitRequest {
  const Plan* plan = nullptr;  // the triad's
  std::vector<std::string> data_paths;
  std::string nominal_path;     // a triad's spec, or one gyro's for all three; may be empty
  std::string out_path;
  SpecFormat format = SpecFormat::kYaml;
  std::string model, serial;
  std::array<TermSettings, 3> terms{};  // each gyro's (TermOptions::MergedTriad)
};

// Reads each gyro's column of every data file, fits, writes the triad's
// spec and prints each gyro's table, the inter-axis angles and the notes.
// `in` carries the options, provenance and observation options.
int FitTriadAndWrite(const TriadFitRequest& request, CampaignInputs in);

}  // namespace gyrocal::cli
