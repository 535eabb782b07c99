// simulate_files.h: a simulated run from a spec and a plan, as `gyrocal
// simulate` and Python's gyrocal.simulate both run it. One dispatch on the
// plan's sensor (one gyro's column, or a triad's three) and one set of
// checks; the rows go to the caller's sink (the program writes CSV, Python
// fills arrays).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "calib/calibration.h"
#include "calib/plan.h"
#include "calib/simulate.h"
#include "calib/spec.h"
#include "calib/triad.h"

namespace gyrocal {

struct SimulateRequest {
  std::string spec_path, plan_path;
  // The log to simulate: this station's alone, as its own log (the plan's
  // data:) holds it; empty: the main log, without the stations that have
  // their own.
  std::string station;
  double max_samples = kDefaultMaxSamples;  // a plan implying more samples is refused
  SimulateOptions options;
};

// A run checked and ready: the gyros and the plan of the one log it gives.
struct Simulation {
  Plan plan;
  SimulateOptions options;
  int gyros = 1;         // 1: one gyro's column (spec); 3: a triad's, x, y and z (triad)
  Spec spec;             // one gyro's plan
  TriadSpec triad;       // a triad's plan: a triad's spec, or one gyro's for all three
  bool chamber = false;  // one gyro's plan with temperature.log_chamber: the chamber's temperature too
  std::vector<std::string> notes;  // what the caller may say before the run (pulse output's quantization)
};

// One sample of the run: its global index and station index, its time, the
// gyros' outputs (in the options' unit; Simulation::gyros of them), the
// gyro's temperature and, with Simulation::chamber, the chamber's.
struct SimulatedSample {
  int64_t k = 0;
  size_t station = 0;
  double t_s = 0;
  std::array<double, 3> output{};
  double temp_C = 0, chamber_C = 0;
};
using SampleSink = std::function<void(const SimulatedSample&)>;

// The spec for the plan's sensor and the options against the plan; throws
// Error naming the file (a triad's spec for one gyro's plan, pulse output
// without the plan's S0).
Simulation PrepareSimulation(const Calibration& calibration, Plan plan, const SimulateOptions& options);
// Reads the spec and the plan, takes the requested log's plan and prepares.
Simulation ReadSimulation(const SimulateRequest& request);
// Simulates, each sample to the sink in order (a triad's after its three
// gyros are simulated: 24 bytes a sample in memory), with the "simulate"
// progress.
void RunSimulation(const Simulation& simulation, const SampleSink& sink);
// The run written as `gyrocal simulate` writes it (io/simulate_csv.h
// SimulatedCsv: time_s, station, each gyro's output, temp_C and, with the
// chamber, temp_chamber_C), atomically. Throws Error.
void WriteSimulationCsv(const Simulation& simulation, const std::string& out_path,
                        const std::string& provenance_comment);
// One gyro's spec over a plan of one gyro, prepared and written so: a run in
// memory to a file in one call. Throws Error.
void SimulateToCsv(const Spec& spec, const Plan& plan, const SimulateOptions& options, const std::string& out_path,
                   const std::string& provenance_comment);

}  // namespace gyrocal
