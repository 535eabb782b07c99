#include "calib/saturation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gyrocal {

SaturationScan::SaturationScan(SaturationColumn column, std::optional<double> full_scale_deg_s)
    : column_(std::move(column)) {
  if (full_scale_deg_s && *full_scale_deg_s > 0 && column_.deg_s_per_unit > 0)
    full_scale_ = *full_scale_deg_s / column_.deg_s_per_unit;
}

void SaturationScan::Count(std::vector<LabelRun>* runs, int64_t index, double t_s, double value,
                           std::string_view label) {
  if (runs->empty() || runs->back().label != label) {
    runs->push_back({});
    runs->back().label = std::string(label);
    runs->back().t0_s = t_s;
  }
  LabelRun& r = runs->back();
  r.t1_s = t_s;
  ++r.samples;
  r.run = r.last_index == index - 1 ? r.run + 1 : 1;
  r.longest = std::max(r.longest, r.run);
  r.last_index = index;
  if (std::abs(value) > std::abs(r.peak)) r.peak = value;
}

// The max side sees the values as they are, the min side negated, so one
// rule serves both.
void SaturationScan::AddToSide(Side* s, bool is_max, double t_s, double value, std::string_view label) {
  const double v = is_max ? value : -value;
  if (!s->seen || v > s->extreme) {
    if (s->seen) s->inside = s->extreme, s->n_inside = s->n_extreme;
    s->seen = true;
    s->extreme = v;
    s->n_extreme = 0;
    s->runs.clear();
  }
  if (v == s->extreme) {
    ++s->n_extreme;
    Count(&s->runs, index_, t_s, value, label);
  } else if (s->n_inside == 0 || v > s->inside) {
    s->inside = v;
    s->n_inside = 1;
  } else if (v == s->inside) {
    ++s->n_inside;
  }
}

void SaturationScan::Add(double t_s, double value, std::string_view label) {
  if (!std::isfinite(value)) return;
  TrackNoise(value, label);
  AddToSide(&max_, true, t_s, value, label);
  AddToSide(&min_, false, t_s, value, label);
  if (full_scale_ && std::abs(value) >= kSaturationFullScaleFraction * *full_scale_)
    Count(&near_full_scale_, index_, t_s, value, label);
  ++index_;
}

void SaturationScan::TrackNoise(double value, std::string_view label) {
  if (index_ == 0 || label != label_) {
    noisy_ = noisy_ || LabelNoisy();
    label_ = std::string(label);
    prev_diff_ = 0;
    diffs_ = turns_ = 0;
  } else if (value != prev_) {  // a repeated value (a clip, a quantized code) neither adds nor turns
    const double d = value - prev_;
    if (prev_diff_ != 0 && (d > 0) != (prev_diff_ > 0)) ++turns_;
    ++diffs_;
    prev_diff_ = d;
  }
  prev_ = value;
}

bool SaturationScan::Piled(const Side& s) const {
  if (!s.seen || s.n_extreme < kSaturationMinSamples) return false;
  if (max_.extreme == -min_.extreme || !(noisy_ || LabelNoisy())) return false;  // constant or noise-free
  if (s.n_extreme >= s.n_inside) return true;
  for (const LabelRun& r : s.runs)
    if (r.longest >= kSaturationLongRun) return true;
  return false;
}

namespace {

// Runs of one label met more than once (its samples not contiguous) joined.
void AddMerged(std::vector<SaturationRun>* out, size_t from, SaturationRun run) {
  for (size_t k = from; k < out->size(); ++k) {
    SaturationRun& o = (*out)[k];
    if (o.label != run.label || o.kind != run.kind) continue;
    o.t1_s = run.t1_s;
    o.samples += run.samples;
    if (std::abs(run.value) > std::abs(o.value)) o.value = run.value;
    return;
  }
  out->push_back(std::move(run));
}

bool HasLabel(const std::vector<SaturationRun>& runs, const std::string& label) {
  return std::any_of(runs.begin(), runs.end(), [&](const SaturationRun& r) { return r.label == label; });
}

}  // namespace

std::vector<SaturationRun> SaturationScan::Finish() const {
  std::vector<SaturationRun> out;
  for (const Side* s : {&max_, &min_}) {
    if (!Piled(*s)) continue;
    const size_t from = out.size();
    for (const LabelRun& r : s->runs)
      AddMerged(&out, from, {column_.name, column_.unit, r.label, SaturationKind::kAtExtreme, r.t0_s, r.t1_s,
                             s == &max_ ? s->extreme : -s->extreme, r.samples, 0.0});
  }
  // A label already named as clipped is not named again for its full scale.
  const std::vector<SaturationRun> clipped = out;
  const size_t from = out.size();
  for (const LabelRun& r : near_full_scale_)
    if (!HasLabel(clipped, r.label))
      AddMerged(&out, from, {column_.name, column_.unit, r.label, SaturationKind::kNearFullScale, r.t0_s, r.t1_s,
                             r.peak, r.samples, *full_scale_});
  return out;
}

std::vector<SaturationRun> FindSaturation(const SaturationColumn& column, const std::vector<double>& t_s,
                                          const std::vector<double>& values, const std::vector<std::string>& labels,
                                          std::optional<double> full_scale_deg_s) {
  SaturationScan scan(column, full_scale_deg_s);
  static const std::string kNone;
  for (size_t k = 0; k < values.size() && k < t_s.size(); ++k)
    scan.Add(t_s[k], values[k], k < labels.size() ? labels[k] : kNone);
  return scan.Finish();
}

std::string SaturationNote(const SaturationRun& r, const std::string& what) {
  char b[512];
  const std::string where = r.label.empty() ? "the data" : what + " " + r.label;
  if (r.kind == SaturationKind::kAtExtreme)
    std::snprintf(b, sizeof b, "%s saturated at %.6g %s in %s from %.1f s to %.1f s (%lld samples)",
                  r.column.c_str(), r.value, r.unit.c_str(), where.c_str(), r.t0_s, r.t1_s,
                  static_cast<long long>(r.samples));
  else
    std::snprintf(b, sizeof b,
                  "%s reaches %.6g %s, at or beyond %g%% of its full scale %.6g %s, in %s from %.1f s to %.1f s "
                  "(%lld samples)",
                  r.column.c_str(), r.value, r.unit.c_str(), 100 * kSaturationFullScaleFraction, r.full_scale,
                  r.unit.c_str(), where.c_str(), r.t0_s, r.t1_s, static_cast<long long>(r.samples));
  return b;
}

}  // namespace gyrocal
