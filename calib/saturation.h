// saturation.h: the one check for a clipped (saturated) output column, for
// every path (single gyro, triad, IMU; the program and Python).
//
// A gyro at its range limit repeats one value, its full-scale code, while
// the rate goes on beyond it. So a column is saturated where:
//  (a) its samples pile up at the column's extreme (its max or its min over
//      the series): at least kSaturationMinSamples samples hold exactly the
//      extreme value and at least as many as hold the next value inside it
//      (a natural tail thins towards the extreme, a clip piles up at it), or
//      a run of kSaturationLongRun consecutive samples holds it. A plateau of
//      equal values inside the range (a quantized MEMS output at rest) is
//      not at the extreme and never counts; nor does a column that holds one
//      value only (constant data, refused by name elsewhere), nor one
//      without noise anywhere (simulated without it: a station is a plateau,
//      or a smooth or periodic line that meets its top value once a turn,
//      and nothing tells a clip from the rate). Noise shows as successive
//      differences that turn sign at least a third of the time over a
//      label's samples; in real data the unclipped stations show it.
//  (b) the caller gives a full scale (full_scale_deg_s, from the plan or the
//      nominal spec): samples at or beyond kSaturationFullScaleFraction of it.
// Streaming: SaturationScan is fed one sample at a time and keeps only what
// lies at the running max and min (no samples), so the single-gyro reader,
// which never holds its data, uses it as the in-memory readers do.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gyrocal {

inline constexpr int64_t kSaturationMinSamples = 10;
inline constexpr int64_t kSaturationLongRun = 50;
inline constexpr double kSaturationFullScaleFraction = 0.99;

// The column scanned: its name as the data has it ("rate_x_deg_s"), the unit
// its values are in as a note shows it ("deg/s"), and deg/s per unit of it
// (to compare with a full scale in deg/s; for a deg/h column 1/3600).
struct SaturationColumn {
  std::string name;
  std::string unit = "deg/s";
  double deg_s_per_unit = 1.0;
};

enum class SaturationKind {
  kAtExtreme,       // (a): samples piled up at the column's max or min
  kNearFullScale,   // (b): samples at or beyond 99% of the full scale
};

// One station's (or pose's) saturated samples of one column.
struct SaturationRun {
  std::string column;     // SaturationColumn::name
  std::string unit;       // SaturationColumn::unit
  std::string label;      // the station or pose, as the caller labelled the samples
  SaturationKind kind = SaturationKind::kAtExtreme;
  double t0_s = 0, t1_s = 0;  // the first and last such sample's time
  double value = 0;           // kAtExtreme: the clip value; kNearFullScale: the largest |value| met, signed
  int64_t samples = 0;        // how many samples of the label are saturated
  double full_scale = 0;      // kNearFullScale: the full scale, in the column's unit
};

class SaturationScan {
 public:
  // full_scale_deg_s: the sensor's range (|rate| it measures), or nullopt.
  explicit SaturationScan(SaturationColumn column, std::optional<double> full_scale_deg_s = std::nullopt);

  // One sample, in time order: its time (s), its value (the column's unit)
  // and its station or pose label (the caller's; a label may be empty).
  // Non-finite values are ignored (the readers refuse them).
  void Add(double t_s, double value, std::string_view label);

  // The saturated runs found, one per label and side, in the order their
  // labels first met them; empty when the column is not saturated.
  std::vector<SaturationRun> Finish() const;

 private:
  struct LabelRun {
    std::string label;
    double t0_s = 0, t1_s = 0;
    int64_t samples = 0;
    int64_t run = 0, longest = 0;  // consecutive samples at the extreme
    int64_t last_index = -2;       // the last sample's index, to see runs
    double peak = 0;               // kNearFullScale: largest |value|, signed
  };
  // The samples at one side's running extreme, and the count of the next
  // value inside it.
  struct Side {
    bool seen = false;
    double extreme = 0, inside = 0;
    int64_t n_extreme = 0, n_inside = 0;
    std::vector<LabelRun> runs;  // at `extreme`, per label met
  };
  void AddToSide(Side* side, bool is_max, double t_s, double value, std::string_view label);
  static void Count(std::vector<LabelRun>* runs, int64_t index, double t_s, double value, std::string_view label);
  bool Piled(const Side& side) const;

  SaturationColumn column_;
  std::optional<double> full_scale_;  // in the column's unit
  int64_t index_ = 0;
  // Whether some label's samples show noise; the label met last, its last
  // value and difference, and how often its differences turned sign.
  bool noisy_ = false;
  std::string label_;
  double prev_ = 0, prev_diff_ = 0;
  int64_t diffs_ = 0, turns_ = 0;
  bool LabelNoisy() const { return diffs_ >= kSaturationMinSamples && 3 * turns_ >= diffs_; }
  void TrackNoise(double value, std::string_view label);
  Side max_, min_;
  std::vector<LabelRun> near_full_scale_;
};

// The runs of one column's series (a convenience over SaturationScan).
std::vector<SaturationRun> FindSaturation(const SaturationColumn& column, const std::vector<double>& t_s,
                                          const std::vector<double>& values, const std::vector<std::string>& labels,
                                          std::optional<double> full_scale_deg_s = std::nullopt);

// The note that names a run, e.g. "rate_x_deg_s saturated at 299.5 deg/s in
// station x-sf+300 from 12.0 s to 72.0 s (6000 samples)"; `what` is the
// label's kind ("station" or "pose").
std::string SaturationNote(const SaturationRun& run, const std::string& what = "station");

}  // namespace gyrocal
