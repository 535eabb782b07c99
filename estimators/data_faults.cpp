#include "estimators/data_faults.h"

#include "calib/error.h"

namespace gyrocal {

namespace {

std::string TimesText(const std::vector<double>& t_s) {
  std::string out;
  for (double t : t_s) out += (out.empty() ? "" : ", ") + MessageNumber(t);
  return out;
}

std::string SpansText(const std::vector<std::array<double, 2>>& spans) {
  std::string out;
  for (const auto& s : spans) out += (out.empty() ? "" : ", ") + MessageNumber(s[0]) + "-" + MessageNumber(s[1]);
  return out;
}

std::string OutlierNote(const std::string& where, const StationFaults& f) {
  const std::string what = std::to_string(f.outliers) + " samples beyond " + MessageNumber(f.outlier_k) +
                           " robust sigmas of their local line (the farthest at " +
                           MessageNumber(f.largest_outlier_sigmas) + "), the first at t = " +
                           TimesText(f.outlier_times_s) + " s from the station's start";
  if (f.clipped > 0) return where + ": " + what + ": clipped (--clip-outliers)";
  return "WARNING: " + where + ": " + what + ": the result rests on them; --clip-outliers K clips them, --exclude " +
         where.substr(where.rfind(' ') + 1) + ":T0-T1 leaves a span out";
}

std::vector<std::string> NotesOf(const std::string& where, const StationFaults& f) {
  std::vector<std::string> notes;
  if (f.excluded) notes.push_back(where + ": excluded from the fit (--exclude or fit.exclude)");
  if (f.outliers > 0) notes.push_back(OutlierNote(where, f));
  if (!f.gaps_s.empty())
    notes.push_back(where + ": gap(s) in the data at t = " + SpansText(f.gaps_s) +
                    " s from the station's start, longer than a fit bridges: the bins use the samples either side");
  if (!f.frozen_s.empty())
    notes.push_back("WARNING: " + where + ": every gyro column repeats its last sample at t = " +
                    SpansText(f.frozen_s) + " s from the station's start: a frozen stream (a logger filling "
                    "samples it lost), not the gyros; the bins there rest on repeated samples; --exclude " +
                    where.substr(where.rfind(' ') + 1) + ":" + MessageNumber(f.frozen_s[0][0]) + "-" +
                    MessageNumber(f.frozen_s[0][1]) + " leaves the span out");
  if (!f.excluded_s.empty())
    notes.push_back(where + ": span(s) t = " + SpansText(f.excluded_s) +
                    " s from the station's start excluded (--exclude or fit.exclude): the bins use the samples "
                    "either side");
  return notes;
}

std::string Where(const Plan& plan, size_t si, const std::vector<const Observations*>& runs, size_t r) {
  return (runs.size() > 1 ? runs[r]->data_path + ", " : std::string()) + "station " + plan.stations[si].id;
}

}  // namespace

std::vector<std::string> StationFaultNotes(const Plan& plan, const std::vector<const Observations*>& runs) {
  std::vector<std::string> notes;
  for (size_t r = 0; r < runs.size(); ++r)
    for (size_t si = 0; si < runs[r]->faults.size(); ++si)
      for (std::string& n : NotesOf(Where(plan, si, runs, r), runs[r]->faults[si])) notes.push_back(std::move(n));
  return notes;
}

std::vector<std::string> StationsWithOutliers(const Plan& plan, const std::vector<const Observations*>& runs) {
  std::vector<std::string> ids;
  for (const Observations* obs : runs)
    for (size_t si = 0; si < obs->faults.size(); ++si)
      if (obs->faults[si].outliers > obs->faults[si].clipped) ids.push_back(plan.stations[si].id);
  return ids;
}

std::vector<std::string> DataEdits(const Plan& plan, const ObservationOptions& options,
                                   const std::vector<const Observations*>& runs) {
  std::vector<std::string> edits;
  if (options.clip_outliers_k)
    edits.push_back("outliers clipped at " + MessageNumber(*options.clip_outliers_k) +
                    " robust sigmas of each block's robust line");
  for (const StationExclusion& e : options.exclude) edits.push_back("excluded: " + e.Text());
  for (size_t r = 0; r < runs.size(); ++r)
    for (size_t si = 0; si < runs[r]->faults.size(); ++si)
      if (runs[r]->faults[si].clipped > 0)
        edits.push_back(Where(plan, si, runs, r) + ": " + std::to_string(runs[r]->faults[si].clipped) +
                        " samples clipped");
  return edits;
}

}  // namespace gyrocal
