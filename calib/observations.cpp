#include "calib/observations.h"

#include "calib/bin_accumulator.h"

#include <algorithm>
#include <cmath>

#include "calib/error.h"
#include "calib/kinematics.h"
#include "calib/units.h"

namespace gyrocal {

bool ObservationOptions::IsValid(std::string* why) const {
  if (!(bin_s > 0)) {
    *why = "bin length must be positive";
    return false;
  }
  if (kinematic_substeps < 1) {
    *why = "kinematic substeps must be at least 1";
    return false;
  }
  if (!(temp_constant_C >= 0)) {
    *why = "temperature tolerance must not be negative";
    return false;
  }
  if (clip_outliers_k && !(*clip_outliers_k > 0)) {
    *why = "--clip-outliers: K must be positive";
    return false;
  }
  return true;
}

BinAccumulator::BinAccumulator(const Plan& plan, const ObservationOptions& options)
    : plan_(plan), options_(options), dt_(1.0 / plan.sample_rate_hz), stations_(plan.stations.size()) {
  // A bin needs two samples for its own scatter; one of 1e-9 s would make a
  // bin of every sample and memory of them all many times over.
  if (!(options.bin_s * plan.sample_rate_hz >= 2))
    throw Error("--bin-s " + MessageNumber(options.bin_s) + ": a bin of fewer than two samples at the plan's " +
                MessageNumber(plan.sample_rate_hz) + " Hz; give at least " + MessageNumber(2 / plan.sample_rate_hz) +
                " s");
  for (const StationExclusion& e : options.exclude) {
    const int si = plan.FindStation(e.station);
    if (si < 0) throw Error(plan.path, 0, "exclude '" + e.Text() + "': the plan has no station '" + e.station + "'");
    if (e.span_s)
      stations_[si].exclude_s.push_back(*e.span_s);
    else
      stations_[si].exclude_all = true;
  }
  for (size_t si = 0; si < stations_.size(); ++si) {
    stations_[si].faults.excluded = stations_[si].exclude_all;
    stations_[si].faults.excluded_s = stations_[si].exclude_s;
    stations_[si].faults.outlier_k = options.clip_outliers_k.value_or(kOutlierWarnSigmas);
  }
}

void BinAccumulator::AddGap(int si, double t_from, double t_to) {
  StationSums& s = stations_[si];
  s.gap_pending = true;
  s.faults.gaps_s.push_back({t_from - s.t_start, t_to - s.t_start});
}

void BinAccumulator::Flush(int si, size_t count) {
  StationSums& s = stations_[si];
  scratch_.resize(count);
  for (size_t i = 0; i < count; ++i) scratch_[i] = s.pending[i].y;
  const bool clip = options_.clip_outliers_k.has_value();
  const OutlierScan scan = ScanOutlierBlock(scratch_.data(), count, s.faults.outlier_k, clip, 0, 5, &flags_);
  s.faults.outliers += scan.count;
  s.faults.clipped += scan.clipped;
  s.faults.largest_outlier_sigmas = std::max(s.faults.largest_outlier_sigmas, scan.largest_sigmas);
  for (int64_t i : scan.first)
    if (s.faults.outlier_times_s.size() < 5) s.faults.outlier_times_s.push_back(s.pending[i].t_rel);
  for (size_t i = 0; i < count; ++i) {
    s.pending[i].y = scratch_[i];
    s.pending[i].outlier = flags_[i] != 0;
    Accumulate(s, s.pending[i]);
  }
  s.scanned += static_cast<int64_t>(count);
  s.pending.erase(s.pending.begin(), s.pending.begin() + static_cast<long>(count));
}

void BinAccumulator::Accumulate(StationSums& s, const PendingSample& p) {
  if (s.bins.empty()) {
    s.y_ref = p.y;
    s.T_ref = p.T;
    s.chamber_ref = std::isnan(p.chamber_C) ? 0.0 : p.chamber_C;
  }
  const double t_rel = p.t_rel;
  const double t_used = t_rel - (s.bins.empty() ? t_rel : s.bins.front().t_first);
  const size_t b = static_cast<size_t>(std::floor((t_used + 0.5 * dt_) / options_.bin_s));
  while (s.bins.size() <= b) {
    s.bins.emplace_back();
    s.bins.back().t_first = t_rel;
  }
  BinSums& bs = s.bins[b];
  const double yc = p.y - s.y_ref, Tc = p.T - s.T_ref;
  ++bs.n;
  bs.sy += yc;
  // The white-noise scatter comes from successive differences, none across
  // a gap nor with an outlier (clipped or not): a spike would make the bin's
  // own sigma hide it.
  if (p.after_gap) s.have_prev = false;
  if (s.have_prev && !p.outlier) {
    const double d = p.y - s.prev_y;
    bs.sdy2 += d * d;
    ++bs.ndy;
  }
  s.have_prev = !p.outlier;
  s.prev_y = p.y;
  bs.st += t_rel;
  bs.stt += t_rel * t_rel;
  bs.sT += Tc;
  bs.stT += t_rel * Tc;
  if (!std::isnan(p.table_rate_deg_s)) {
    bs.s_table += p.table_rate_deg_s;
    ++bs.n_table;
  }
  if (!std::isnan(p.chamber_C)) {
    const double Cc = p.chamber_C - s.chamber_ref;
    bs.sC += Cc;
    bs.stC += t_rel * Cc;
    ++bs.n_chamber;
  }
}

std::vector<StationFaults> BinAccumulator::Faults() const {
  std::vector<StationFaults> out;
  for (const StationSums& s : stations_) out.push_back(s.faults);
  return out;
}

double BinAccumulator::Slope(const BinSums& b) { return LineSlope(b, b.sT, b.stT); }

double BinAccumulator::LineSlope(const BinSums& b, double s_x, double s_tx) {
  if (b.n < 2) return 0.0;
  const double t_mean = b.st / b.n;
  const double var_t = b.stt / b.n - t_mean * t_mean;
  if (!(var_t > 0)) return 0.0;
  return (s_tx / b.n - t_mean * (s_x / b.n)) / var_t;
}
std::vector<Bin> BinAccumulator::Finish() {
  for (size_t si = 0; si < stations_.size(); ++si)
    if (!stations_[si].pending.empty()) Flush(static_cast<int>(si), stations_[si].pending.size());
  std::vector<Bin> out;
  for (size_t si = 0; si < stations_.size(); ++si) {
    const StationSums& s = stations_[si];
    const Station& st = plan_.stations[si];
    if (s.bins.empty()) continue;
    // One bin when the temperature line moves less than the tolerance over
    // the station; else bins of bin_s, a short last one joined to the one
    // before it.
    BinSums all;
    for (const auto& b : s.bins) all.Merge(b);
    std::vector<BinSums> bins;
    const double span_C = std::abs(Slope(all)) * all.n * dt_;
    // A chamber's log: the gyro's own temperature may still move where the
    // chamber's does not (its lag), so every station is cut.
    const bool chamber = plan_.temperature_source == TemperatureSource::kChamber;
    // With the chamber's column beside the sensor's, the lag between them is
    // measured bin by bin: a station is cut where either moves.
    const bool chamber_moves = all.n_chamber == all.n &&
                               std::abs(LineSlope(all, all.sC, all.stC)) * all.n * dt_ >= options_.temp_constant_C;
    if (!chamber && !chamber_moves && st.temp_ramp_C_per_min == 0.0 && span_C < options_.temp_constant_C) {
      bins.push_back(all);
    } else {
      for (const auto& b : s.bins) {
        if (!bins.empty() && b.n * dt_ < 0.5 * options_.bin_s)
          bins.back().Merge(b);
        else
          bins.push_back(b);
      }
    }
    const StationKinematics kin(plan_, st);
    for (const auto& b : bins) {
      Bin o;
      o.station = static_cast<int>(si);
      o.samples = b.n;
      o.t_start_s = s.t_start + b.t_first;
      o.duration_s = b.n * dt_;
      const int64_t k = options_.kinematic_substeps;
      o.omega_RA_deg_h = kin.MeanOmega_RA_deg_h(b.t_first, dt_ / k, b.n * k);
      kin.MeanSpecificForce(b.t_first, dt_ / k, b.n * k, &o.f_RA_g, &o.ff_RA_g2);
      if (b.n_table == b.n) {  // every sample has its measured rate: the reference is what the table did
        o.table_rate_deg_s = b.s_table / b.n_table;
        o.omega_RA_deg_h += units::DegSToDegH(*o.table_rate_deg_s - st.table_rate_deg_s) * kin.TableAxis_RA();
      }
      o.mean_output_deg_h = s.y_ref + b.sy / b.n;
      o.sample_var_deg_h2 = b.ndy > 0 ? b.sdy2 / (2.0 * b.ndy) : 0.0;
      const double t_mean = b.st / b.n;
      const double var_t = std::max(0.0, b.stt / b.n - t_mean * t_mean);
      const double slope = Slope(b);
      o.temp_mean_C = s.T_ref + b.sT / b.n;
      o.temp_spread_C = std::abs(slope) * std::sqrt(var_t);
      o.dTdt_C_per_min = 60.0 * slope;
      if (b.n_chamber == b.n) {  // every sample has the chamber's temperature
        o.chamber_mean_C = s.chamber_ref + b.sC / b.n;
        o.chamber_dTdt_C_per_min = 60.0 * LineSlope(b, b.sC, b.stC);
      }
      out.push_back(o);
    }
  }
  return out;
}
std::vector<int> AddAllanStations(const Plan& plan, Observations* obs) {
  std::vector<int> slot(plan.stations.size(), -1);
  for (size_t i = 0; i < plan.stations.size(); ++i)
    if (plan.stations[i].allan) {
      slot[i] = static_cast<int>(obs->allan.size());
      obs->allan.push_back({static_cast<int>(i), 1.0 / plan.sample_rate_hz, {}, {}, {}, {}, 0});
    }
  return slot;
}

std::vector<Bin> PredictedBins(const Plan& plan, const ObservationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  BinAccumulator acc(plan, options);
  for (size_t si = 0; si < plan.stations.size(); ++si) {
    const Station& st = plan.stations[si];
    // A station's own log (data:) gives the noise terms only, as in a fit.
    if (st.HasOwnLog()) continue;
    for (int64_t j = 0; j < st.num_samples; ++j) {
      const double t = plan.SampleTime_s(st.first_sample + j);
      acc.Add(static_cast<int>(si), t, 0.0, StationTemp_C(st, j / plan.sample_rate_hz));
    }
  }
  return acc.Finish();
}

}  // namespace gyrocal
