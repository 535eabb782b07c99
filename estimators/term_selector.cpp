// term_selector.cpp: which noise terms an Allan curve supports
// (term_selector.h): the candidates made, started and solved, the
// correlation and model error they are weighed under, and the choice among
// them, checked against the curve.
#include "estimators/term_selector.h"

#include <boost/math/distributions/chi_squared.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "calib/noise.h"
#include "calib/parallel.h"
#include "estimators/allan_covariance.h"
#include "estimators/term_selection.h"

namespace gyrocal::noise_fit_detail {

namespace {

constexpr int kCorrelationRounds = 3;
constexpr int kFloorRounds = 3;
// The 5% test of a rise the curve shows (MeetingTheCurve).
constexpr double kRiseChi2 = 3.841458820694124;  // chi-square(1) quantile at 0.95

// A model's deviation missing a point's: beyond twice the 68% interval's
// half-width on its side (about the 95% bound; no chance scatter of a 68%
// interval explains it).
bool Missed(double model, double data, double lo, double hi) {
  return model < data - 2 * (data - lo) || model > data + 2 * (hi - data);
}

}  // namespace

TermSelector::TermSelector(const std::vector<AdevPoint>& pts, double rate_to_deg_h, bool model_filter,
                           const Eigen::MatrixXd* seed_rho)
    : pts_(pts), rate_to_deg_h_(rate_to_deg_h), avar_(Avar(pts, rate_to_deg_h)), model_filter_(model_filter),
      start_(StartFit()), seeded_(seed_rho != nullptr) {
  if (seed_rho) {
    rho_ = *seed_rho;
  } else {
    const Points independent(pts_, avar_, Eigen::MatrixXd::Identity(pts_.size(), pts_.size()));
    rho_ = AvarCorrelation(Factors(pts_), SampleInterval_s(pts_), TermsOf(Solve(pts_, independent, start_)));
  }
  points_ = std::make_unique<Points>(pts_, avar_, rho_);
}

Fit TermSelector::Choose() {
  // The correlation is that of the model which fits the points best
  // (whether or not its terms pass the test: the noise mix at each tau is
  // what it needs), found by iteration from the first fit's. The first
  // round only needs a model that fits, so it solves the largest
  // candidates; a full round follows, and another only where the
  // best-fitting model's correlation differs from the one it was fitted
  // with by 0.02 or more (two models that both meet the curve give nearly
  // the same). A seeded choice starts at the full round.
  for (int round = seeded_ ? 1 : 0; round < kCorrelationRounds; ++round) {
    SolveCandidates(round == 0);
    const Fit& fitting = BestFitting();
    if (!fitting.ok || round + 1 == kCorrelationRounds) break;
    Eigen::MatrixXd rho = AvarCorrelation(Factors(pts_), SampleInterval_s(pts_), TermsOf(fitting));
    const bool settled = round > 0 && (rho - rho_).cwiseAbs().maxCoeff() < 0.02;
    if (settled) break;
    rho_ = std::move(rho);
    points_ = std::make_unique<Points>(pts_, avar_, rho_);
  }
  const Fit chosen = ChooseUnderOverdispersion();
  // A misfit of the best-fitting candidate beyond chance, scaled into
  // every point's chi^2 (the overdispersion), weighs the long taus' few
  // edf as if they shared the short taus' misfit: a term that only they
  // show (the last octaves' rise) is then refused, and the choice lies
  // below the data there. Then the misfit is taken for what it is, a
  // shape no term follows, given to each point as a model error
  // (ModelErrorFloor), and the choice is made again under it.
  if (!chosen.ok || !MisfitBeyondChance(BestFitting()) || !MissesTheEndLow(chosen)) return chosen;
  return ChooseUnderModelError(chosen);
}

// The choice made again under a model error of every point. The model
// error is found with the fits it weighs: from the best-fitting
// candidate's residuals, the candidates fitted again under it, until it
// settles (to 10%; at most kFloorRounds). The choice is kept only when
// it misses fewer taus of the data's own bounds than `chosen` does: on a
// white record whose fit strays beyond chance, the model error would
// otherwise free the shortest taus (edf 1e5) to follow the longest, and
// the white level with them.
Fit TermSelector::ChooseUnderModelError(const Fit& chosen) {
  const std::string before_note = curve_choice_;
  const int before_misses = Misses(chosen);
  for (int round = 0; round < kFloorRounds && BestFitting().ok; ++round) {
    const double v = ModelErrorFloor(BestFitting());
    if (round > 0 && std::abs(std::sqrt(v) - std::sqrt(floor_var_)) < 0.1 * std::sqrt(floor_var_)) break;
    floor_var_ = v;
    points_ = std::make_unique<Points>(pts_, avar_, rho_, floor_var_);
    SolveCandidates(false);
  }
  curve_choice_.clear();
  const Fit under = ChooseUnderOverdispersion();
  const double floor_var = floor_var_;
  floor_var_ = 0;  // the data's own bounds
  if (Misses(under) >= before_misses) {
    // The candidates as they were, for the notes (Alternative).
    points_ = std::make_unique<Points>(pts_, avar_, rho_);
    SolveCandidates(false);
    ChooseUnderOverdispersion();
    curve_choice_ = before_note;
    return chosen;
  }
  floor_var_ = floor_var;
  if (curve_choice_.empty()) curve_choice_ = ModelErrorNote(under, chosen);
  return under;
}

std::string TermSelector::ModelErrorNote(const Fit& under, const Fit& chosen) const {
  char text[240];
  if (SameTerms(under, chosen)) {
    std::snprintf(text, sizeof text,
                  "%s fitted under a model error of %.2g%% in each tau's deviation (the best fit's misfit beyond "
                  "chance)",
                  TermNames(under).c_str(), 50 * std::sqrt(floor_var_));
  } else {
    std::snprintf(text, sizeof text,
                  "%s chosen under a model error of %.2g%% in each tau's deviation (the best fit's misfit beyond "
                  "chance); under the misfit scaled into every tau, %s, below the data at the last taus",
                  TermNames(under).c_str(), 50 * std::sqrt(floor_var_), TermNames(chosen).c_str());
  }
  return text;
}

// The choice under the points' current covariance: the best valid score,
// checked against the curve.
Fit TermSelector::ChooseUnderOverdispersion() {
  // The overdispersion: chi^2/dof of the candidate that fits best.
  const Fit& fitting = BestFitting();
  overdispersion_ = 1.0;
  if (fitting.ok) overdispersion_ = std::max(1.0, fitting.chi2 / (static_cast<int>(pts_.size()) - fitting.Params()));
  Fit best;
  if (!BestValid(&best)) return BestSingleTerm();
  return MeetingTheCurve(FloorOverMarkov(best));
}

// A Gauss-Markov term must show its fall. When the choice holds one, and
// a candidate with B in its place (flat or cut off at f0; the other
// power-law terms the same) scores within the term test's threshold of it
// (a tie within chance), the taus from an octave past the Markov's Allan
// peak (2 x 1.89 T_c) decide: a Markov there falls as 1/tau, a flicker
// floor stays. When the data there lie nearer the floor (their chi^2 at
// each point's own sd, under any model error), B is the choice. The
// short taus, where the edf is thousands, do not tell a Markov's rise from
// that of a cut-off floor; the long taus, with their few edf, are the only
// ones that can, and a tie is where they must be heard.
Fit TermSelector::FloorOverMarkov(const Fit& best) {
  if (!best.on[kMarkovVar]) return best;
  const double tail_from_s = 2 * kMarkovAllanPeakTauOverTc * std::exp(best.p[kMarkovTc]);
  const double markov_tail = TailChi2(best, tail_from_s);
  const Fit* pick = nullptr;
  for (Fit& f : cands_) {
    if (!f.ok || f.on[kMarkovVar] || !f.on[kB_deg_h] || Score(f) - Score(best) >= kTermTestChi2) continue;
    bool same_others = true;
    for (int k = 0; k < kPowerTerms; ++k) same_others = same_others && (k == kB_deg_h || f.on[k] == best.on[k]);
    if (!same_others || TailChi2(f, tail_from_s) >= markov_tail) continue;
    if (pick && Score(f) >= Score(*pick)) continue;
    if (!f.have_sd) Covariance(pts_, *points_, &f);
    if (Valid(f)) pick = &f;
  }
  if (!pick) return best;
  char text[240];
  std::snprintf(text, sizeof text,
                "%s chosen over %s (chi2 %.3g against %.3g, within chance): from %.3g s, where a Markov term "
                "falls, the data stay on the floor (chi2 %.3g against %.3g there)",
                TermNames(*pick).c_str(), TermNames(best).c_str(), pick->chi2, best.chi2, tail_from_s,
                TailChi2(*pick, tail_from_s), markov_tail);
  curve_choice_ = text;
  return *pick;
}

// The chi^2 of a fit's model at the points from tau_from_s on, each at its
// own sd of ln avar (sqrt(2/edf), widened by any model error), as if
// independent: how well the long taus alone follow the model.
double TermSelector::TailChi2(const Fit& f, double tau_from_s) const {
  double chi2 = 0;
  for (size_t i = 0; i < pts_.size(); ++i) {
    if (pts_[i].tau_s < tau_from_s) continue;
    const double e = points_->target[i] - std::log(ModelAvar(f, pts_[i].tau_s));
    chi2 += e * e / (2.0 / pts_[i].edf + floor_var_);
  }
  return chi2;
}

std::string TermSelector::ChoiceNote(const Fit& chosen) const {
  return curve_choice_.empty() ? Alternative(chosen) : curve_choice_;
}

// Another set of terms the data cannot rule out, as text for the notes:
// "N + B + K fits nearly as well (chi2 19.1 against 25.6)"; empty when
// none. Either it fits clearly better (chi^2 / c lower by half the test's
// threshold) yet missed the test (score within it), or it is as simple
// and scores within 2 of the chosen one. A term that lowers chi^2 by
// next to nothing is no alternative.
std::string TermSelector::Alternative(const Fit& chosen) const {
  const Fit* alt = nullptr;
  for (const Fit& f : cands_) {
    if (!f.ok || SameTerms(f, chosen) || !Rival(f, chosen)) continue;
    if (!alt || Score(f) < Score(*alt)) alt = &f;
  }
  if (!alt) return "";
  const std::string terms = TermNames(*alt);
  char text[160];
  std::snprintf(text, sizeof text, "%s fits nearly as well (chi2 %.3g against %.3g; the fewer terms kept)",
                terms.c_str(), alt->chi2, chosen.chi2);
  return text;
}

// The candidates solved: the power-law subsets first; each Gauss-Markov
// candidate then starts from its subset's solution, the Markov term taking
// the excess over it at its start tau (from cold starts, B and the Markov
// term share a bump between them and the fit stops in a poor minimum).
// largest_only: of the Gauss-Markov candidates, only those with three
// power-law terms. The others are marked not ok.
void TermSelector::SolveCandidates(bool largest_only) {
  cands_.clear();
  MakeCandidates();
  std::vector<size_t> power, markov, cutoff;
  for (size_t i = 0; i < cands_.size(); ++i) {
    const Fit& c = cands_[i];
    if (c.on[kBCutoff]) {
      if (largest_only) {
        cands_[i].ok = false;  // not solved
      } else {
        cutoff.push_back(i);
      }
    } else if (!c.on[kMarkovVar]) {
      power.push_back(i);
    } else if (!largest_only || c.on[0] + c.on[1] + c.on[2] + c.on[3] + c.on[4] == 3) {
      markov.push_back(i);
    } else {
      cands_[i].ok = false;  // not solved
    }
  }
  SolveAll(power, true);
  std::vector<size_t> worth;
  for (size_t i : markov) {
    if (WarmStart(&cands_[i])) {
      worth.push_back(i);
    } else {
      cands_[i].ok = false;  // not solved
    }
  }
  for (size_t i : cutoff) {
    if (WarmStartCutoff(&cands_[i])) {
      worth.push_back(i);
    } else {
      cands_[i].ok = false;  // not solved
    }
  }
  SolveAll(worth);
}

// Whether a fit's chi^2 exceeds the 99% point of chi^2 with its dof.
bool TermSelector::MisfitBeyondChance(const Fit& f) const {
  const int dof = static_cast<int>(pts_.size()) - f.Params();
  return dof > 0 && f.chi2 > boost::math::quantile(boost::math::chi_squared(dof), 0.99);
}

// The variance v of a model error of ln avar, the same at every point and
// independent between them, under which the fit f (held) has chi^2 = dof.
// The points' errors are then scatter where the estimate's own is large
// (the long taus, edf a few) and the model's where it is small (the short
// taus of a long log, edf 1e5, where a sensor's shape of a few percent
// outweighs every long-tau point): a chi^2 scaled as a whole would read
// that shape as scatter at the long taus too and drown their terms.
double TermSelector::ModelErrorFloor(const Fit& f) const {
  const int n = static_cast<int>(pts_.size());
  Eigen::VectorXd e(n), sd(n);
  for (int i = 0; i < n; ++i) {
    e[i] = points_->target[static_cast<size_t>(i)] - std::log(ModelAvar(f, pts_[static_cast<size_t>(i)].tau_s));
    sd[i] = std::sqrt(2.0 / pts_[static_cast<size_t>(i)].edf);
  }
  const Eigen::MatrixXd cov = sd.asDiagonal() * rho_ * sd.asDiagonal();
  const double dof = n - f.Params();
  auto chi2 = [&](double v) {
    Eigen::MatrixXd c = cov;
    c.diagonal().array() += v;
    return e.dot(c.llt().solve(e));
  };
  double lo = 0, hi = 1;  // ln avar errors of 100% bound it
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (chi2(mid) > dof ? lo : hi) = mid;
  }
  return hi;
}

// The solved candidate of least chi^2/dof (a failed fit when none is ok).
// A rolled-off B is left out: the points' correlation (AvarCorrelation)
// knows B's flicker only as flat, so a roll-off's would be stated as flat
// flicker down to the shortest taus; the correlation, the overdispersion
// and the model error come from the candidates whose terms it states.
const Fit& TermSelector::BestFitting() const {
  static const Fit kNone;
  const Fit* best = &kNone;
  double least = INFINITY;
  for (const Fit& f : cands_) {
    const int dof = static_cast<int>(pts_.size()) - f.Params();
    if (f.ok && !f.on[kBCutoff] && dof > 0 && f.chi2 / dof < least) {
      least = f.chi2 / dof;
      best = &f;
    }
  }
  return *best;
}

std::vector<double> TermSelector::Avar(const std::vector<AdevPoint>& pts, double rate_to_deg_h) {
  std::vector<double> avar;
  for (const auto& p : pts) avar.push_back(std::pow(p.adev * rate_to_deg_h, 2));
  return avar;
}

// Each power-law term started between the least and the most the points
// allow it (avar / basis over the taus), bounded at 100 times the most.
Fit TermSelector::StartFit() const {
  Fit f;
  for (int k = 0; k < kPowerTerms; ++k) {
    double lo = INFINITY, hi = 0;
    for (size_t i = 0; i < pts_.size(); ++i) {
      const double c = avar_[i] / std::pow(pts_[i].tau_s, k - 2);
      lo = std::min(lo, c);
      hi = std::max(hi, c);
    }
    f.p[k] = 0.5 * (std::log(lo) + std::log(hi)) - std::log(2.0);
    f.upper[k] = std::log(100.0 * hi);
    f.on[k] = true;
  }
  f.p[kFilterT] = 0.05 * pts_.front().tau_s;
  f.on[kFilterT] = model_filter_;
  return f;
}

void TermSelector::MakeCandidates() {
  for (int mask = 1; mask < (1 << kPowerTerms); ++mask) {
    const int size = __builtin_popcount(mask);
    for (int with_gm = 0; with_gm <= (size <= 3 && pts_.size() >= 6 ? 1 : 0); ++with_gm) {
      // Gauss-Markov starts at every other tau (T_c four times apart; the
      // fit moves it between).
      const size_t first = with_gm ? 2 : 0, last = with_gm ? pts_.size() - 2 : 1;
      for (size_t i = first; i < last; i += with_gm ? 2 : 1) {
        Fit g = start_;
        for (int k = 0; k < kPowerTerms; ++k) g.on[k] = (mask >> k) & 1;
        g.on[kFilterT] = model_filter_ && g.on[kN_deg_rt_h];
        if (with_gm) {
          g.on[kMarkovVar] = g.on[kMarkovTc] = true;
          g.p[kMarkovVar] = std::log(0.5 * avar_[i] / kMarkovAllanPeakShare);
          g.upper[kMarkovVar] = std::log(100.0 * avar_[i]);
          g.p[kMarkovTc] = std::log(pts_[i].tau_s / kMarkovAllanPeakTauOverTc);
        }
        if (!with_gm) power_of_mask_[static_cast<size_t>(mask)] = cands_.size();
        cands_.push_back(g);
      }
    }
    // B rolled off above f0: with at most two other power-law terms and no
    // Markov term, started with half its floor (R = 1.6) at every other tau.
    if (!((mask >> kB_deg_h) & 1) || size > 3 || pts_.size() < 6) continue;
    for (size_t i = 2; i + 2 < pts_.size(); i += 2) {
      Fit g = start_;
      for (int k = 0; k < kPowerTerms; ++k) g.on[k] = (mask >> k) & 1;
      g.on[kFilterT] = model_filter_ && g.on[kN_deg_rt_h];
      g.on[kBCutoff] = true;
      g.p[kBCutoff] = std::log(1.6 / (2 * M_PI * pts_[i].tau_s));
      cands_.push_back(g);
    }
  }
}

// g's power-law terms and filter set from the solved power-law candidate
// of the same terms, which is returned; none when that one failed.
const Fit* TermSelector::StartFromPowerLaw(Fit* g) const {
  int mask = 0;
  for (int k = 0; k < kPowerTerms; ++k) mask |= g->on[k] ? 1 << k : 0;
  const Fit& base = cands_[power_of_mask_[static_cast<size_t>(mask)]];
  if (!base.ok) return nullptr;
  for (int k = 0; k < kPowerTerms; ++k) g->p[k] = base.p[k];
  g->p[kFilterT] = base.p[kFilterT];
  return &base;
}

// A cut-off B candidate started from the solved power-law candidate of
// its terms (B at that fit's floor). Returns whether it is worth solving:
// the rise must show as data below that fit's flat floor, by more than two
// standard deviations of the point, at a tau no longer than twice the
// start's.
bool TermSelector::WarmStartCutoff(Fit* g) const {
  const Fit* start = StartFromPowerLaw(g);
  if (!start) return true;
  const Fit& base = *start;
  const double start_tau = 1.6 / (2 * M_PI * std::exp(g->p[kBCutoff]));
  bool below = false;
  for (size_t i = 0; i < pts_.size() && pts_[i].tau_s <= 2 * start_tau; ++i)
    below = below || std::log(ModelAvar(base, pts_[i].tau_s) / avar_[i]) > 2 * std::sqrt(2 / pts_[i].edf);
  return below;
}

// A Gauss-Markov candidate started from the solved power-law candidate
// of its terms, its Markov term at the excess of the data over that fit
// at the start tau (at least a tenth of the data there). Returns whether
// the candidate is worth solving: a Markov bump must show as data above
// the subset's fit, by more than two standard deviations of the point, at
// the start tau or a neighbour.
bool TermSelector::WarmStart(Fit* g) const {
  const Fit* start = StartFromPowerLaw(g);
  if (!start) return true;
  const Fit& base = *start;
  const double tau = kMarkovAllanPeakTauOverTc * std::exp(g->p[kMarkovTc]);
  size_t at = 0;  // the point nearest the start tau
  for (size_t i = 1; i < pts_.size(); ++i)
    if (std::abs(std::log(pts_[i].tau_s / tau)) < std::abs(std::log(pts_[at].tau_s / tau))) at = i;
  g->p[kMarkovVar] = std::log(std::max(avar_[at] - ModelAvar(base, tau), 0.1 * avar_[at]) / kMarkovAllanPeakShare);
  bool excess = false;
  for (size_t i = at > 0 ? at - 1 : 0; i <= std::min(at + 1, pts_.size() - 1); ++i)
    excess = excess || std::log(avar_[i] / ModelAvar(base, pts_[i].tau_s)) > 2 * std::sqrt(2 / pts_[i].edf);
  return excess;
}

// The candidates fitted on two threads (the choice is made in order
// afterwards, the same as one thread would make).
// both_starts: each also from LinearStart, keeping the fit of lower chi^2.
void TermSelector::SolveAll(const std::vector<size_t>& which, bool both_starts) {
  RunTasks(which.size(), 2, [&](size_t k) {
    Fit& c = cands_[which[k]];
    const Fit from_linear = both_starts ? Solve(pts_, *points_, LinearStart(pts_, avar_, c)) : Fit{};
    c = Solve(pts_, *points_, c);
    if (from_linear.ok && (!c.ok || from_linear.chi2 < c.chi2)) c = from_linear;
  });
}

// A candidate whose every term is `sigmas` from zero and, when asked,
// stands out of the scatter somewhere.
bool TermSelector::Valid(const Fit& fit, double sigmas, bool visible) const {
  if (!fit.ok) return false;
  // A Gauss-Markov term at the edge of the fitted taus is not resolved. At
  // the short end (T_c within two octaves of the shortest tau) it is white
  // noise plus a shape of the first octaves, the very place a sensor's
  // filter leaves its mark; at the long end (its Allan peak, 1.89 T_c, in
  // the last octave) an unfinished rise.
  if (fit.on[kMarkovVar]) {
    const double tc = std::exp(fit.p[kMarkovTc]);
    if (tc < 4 * pts_.front().tau_s || kMarkovAllanPeakTauOverTc * tc > pts_.back().tau_s / 2) return false;
  }
  // B's roll-off is resolved when its rise lies inside the fitted taus
  // (Clamp's bounds, not at them: there the flat B or no B at all says the
  // same with fewer parameters), and its sigma is finite.
  if (fit.on[kBCutoff]) {
    const double t_min = 1.0 / (2 * M_PI * std::exp(fit.p[kBCutoff]));
    if (t_min < 0.5 * pts_[1].tau_s * 1.01 || 5 * t_min > pts_[pts_.size() - 3].tau_s * 0.99) return false;
    if (!(fit.sd[kBCutoff] > 0) || !std::isfinite(fit.sd[kBCutoff])) return false;
  }
  for (int k = 0; k <= kMarkovVar; ++k) {
    if (!fit.on[k]) continue;
    if (!(fit.sd[k] > 0) || sigmas * std::sqrt(overdispersion_) * fit.sd[k] > 1.0) return false;
    if (visible && MaxVisibility(fit, k, pts_) < 1) return false;  // must stand out of the scatter somewhere
  }
  return true;
}
double TermSelector::Score(const Fit& fit) const { return fit.chi2 / overdispersion_ + kTermTestChi2 * fit.Params(); }
bool TermSelector::Rival(const Fit& f, const Fit& chosen) const {
  const double gap = Score(f) - Score(chosen);
  const bool better = (chosen.chi2 - f.chi2) / overdispersion_ >= 0.5 * kTermTestChi2 && gap < kTermTestChi2;
  const bool as_simple = f.Params() <= chosen.Params() && gap < 2.0;
  return better || as_simple;
}
bool TermSelector::SameTerms(const Fit& a, const Fit& b) {
  for (int k = 0; k <= kMarkovVar; ++k)
    if (a.on[k] != b.on[k]) return false;
  return a.on[kBCutoff] == b.on[kBCutoff];
}

// Whether a fit's model misses point i (beyond twice its 68% bound,
// Missed): -1 below the data, +1 above, 0 not.
// Under a model error (ModelErrorVar), each side's ln half-width is
// widened by it (in quadrature; half of ln avar's).
int TermSelector::MissAt(const Fit& f, size_t i) const {
  const double model = std::sqrt(ModelAvar(f, pts_[i].tau_s)), data = std::sqrt(avar_[i]);
  auto widen = [&](double bound) {
    const double ln_half = std::log(bound / data);
    return data * std::exp(std::copysign(std::sqrt(ln_half * ln_half + 0.25 * floor_var_), ln_half));
  };
  if (!Missed(model, data, widen(pts_[i].adev_lo * rate_to_deg_h_), widen(pts_[i].adev_hi * rate_to_deg_h_))) return 0;
  return model < data ? -1 : 1;
}
int TermSelector::Misses(const Fit& f) const {
  int n = 0;
  for (size_t i = 0; i < pts_.size(); ++i) n += MissAt(f, i) != 0;
  return n;
}
// Whether the model falls below the data beyond their bounds at one of
// the last two taus: the mark of a rise it leaves out.
bool TermSelector::MissesTheEndLow(const Fit& f) const {
  for (size_t i = pts_.size() >= 2 ? pts_.size() - 2 : 0; i < pts_.size(); ++i)
    if (MissAt(f, i) < 0) return true;
  return false;
}

// The score's choice, checked against the curve. Two rules:
//  - A model that misses two or more points, one of them below the data
//    at the last two taus, gives way to the same with K or R added when
//    that misses at most one and passes the 5% test (chi2 lower by 3.84;
//    the 1% test alone leaves out a rise of the last octaves, where the
//    edf is few). One missed point stays scatter, as a flicker record's
//    last point often is; a hump in the middle is no rise. Its terms need
//    be 1 sigma from zero. A rise that B in its place fits as well
//    (FlatAlike) is no one term's: the model stays, and the notes say so.
//  - A model that misses three or more points gives way to one that fits
//    better (lower chi2) and misses at most half as many: under a large
//    overdispersion the penalty per parameter outweighs a misfit that
//    sits at half the curve.
// The pick misses fewest, then scores least.
Fit TermSelector::MeetingTheCurve(const Fit& best) {
  const int misses = Misses(best);
  const bool end_low = MissesTheEndLow(best);
  const Fit* pick = nullptr;
  const Fit* ambiguous = nullptr;
  int pick_misses = misses;
  for (Fit& f : cands_) {
    if (!f.ok || SameTerms(f, best)) continue;
    const int f_misses = Misses(f);
    const bool fits_rise = misses >= 2 && f_misses <= 1 && end_low && AddsOnlyRise(best, f) &&
                           (best.chi2 - f.chi2) / overdispersion_ >= kRiseChi2;
    const bool meets = misses >= 3 && 2 * f_misses <= misses && f.chi2 < best.chi2;
    if (!fits_rise && !meets) continue;
    if (AddsOnlyRise(best, f) && FlatAlike(f)) {
      if (!ambiguous || Score(f) < Score(*ambiguous)) ambiguous = &f;
      continue;
    }
    if (pick && (f_misses > pick_misses || (f_misses == pick_misses && Score(f) >= Score(*pick)))) continue;
    if (!f.have_sd) Covariance(pts_, *points_, &f);
    // The rise is in the last octaves, whose edf is few: there its term
    // cannot stand out of one point's scatter, only of theirs together
    // (the chi2 it gains), and 1 sigma from zero is asked of it.
    if (fits_rise ? Valid(f, 1.0, false) : Valid(f)) {
      pick = &f;
      pick_misses = f_misses;
    }
  }
  if (!pick && ambiguous) curve_choice_ = UnattributedRiseNote(best, *ambiguous);
  if (!pick) return best;
  char text[200];
  std::snprintf(text, sizeof text, "%s chosen over %s (chi2 %.3g against %.3g), which misses %d tau%s against %d",
                TermNames(*pick).c_str(), TermNames(best).c_str(), pick->chi2, best.chi2, misses,
                misses == 1 ? "" : "s", pick_misses);
  curve_choice_ = text;
  return *pick;
}

// Whether the rise `more` adds (K or R) fits the last taus no better than
// a flicker floor would: the same terms with B in the rise's place (flat B,
// not yet in them) within the rise test's chi2. A short record's last
// octaves lie above white noise alike for a floor and a rise; the slope
// that tells them apart needs more octaves than it has, and a value for K
// would name a term the data cannot attribute.
bool TermSelector::FlatAlike(const Fit& more) const {
  if (more.on[kB_deg_h]) return false;
  for (const Fit& g : cands_) {
    if (!g.ok || !g.on[kB_deg_h] || g.on[kBCutoff] || g.on[kMarkovVar]) continue;
    bool same_others = true;
    for (int k = 0; k < kPowerTerms; ++k)
      same_others = same_others && (k == kB_deg_h || k == kK_deg_h_rt_h || k == kR_deg_h2 || g.on[k] == more.on[k]);
    if (!same_others || g.on[kK_deg_h_rt_h] || g.on[kR_deg_h2]) continue;
    if ((g.chi2 - more.chi2) / overdispersion_ < kRiseChi2) return true;
  }
  return false;
}

std::string TermSelector::UnattributedRiseNote(const Fit& best, const Fit& rise) const {
  char text[240];
  std::snprintf(text, sizeof text,
                "the last taus lie above %s, as a flicker floor (B) or a rise (%s, chi2 %.3g against %.3g) would "
                "alike: too few octaves to tell which, so each is given its bound",
                TermNames(best).c_str(), TermNames(rise).c_str(), rise.chi2, best.chi2);
  return text;
}

// Whether `more` is `base` with a rate random walk or a rate ramp added:
// the terms of the last octaves' rise.
bool TermSelector::AddsOnlyRise(const Fit& base, const Fit& more) {
  if (base.on[kBCutoff] != more.on[kBCutoff]) return false;
  bool added = false;
  for (int k = 0; k <= kMarkovVar; ++k) {
    if (base.on[k] && !more.on[k]) return false;
    if (!base.on[k] && more.on[k]) {
      if (k != kK_deg_h_rt_h && k != kR_deg_h2) return false;
      added = true;
    }
  }
  return added;
}

std::string TermSelector::TermNames(const Fit& f) {
  static const char* kShort[] = {"Q", "N", "B", "K", "R", "Gauss-Markov"};
  std::string terms;
  for (int k = 0; k <= kMarkovVar; ++k)
    if (f.on[k]) terms += (terms.empty() ? "" : " + ") + std::string(kShort[k]) + (k == kB_deg_h && f.on[kBCutoff] ? " rolled off at f0" : "");
  return terms;
}

// The valid candidate of least score among the solved ones: the best
// score first, the first valid one wins (sigmas are only computed here:
// most candidates never need them). Equal scores keep the candidates'
// order. (Preferring a candidate that meets every point would chase the
// long taus' scatter: a flicker record often puts its last point beyond
// twice its 68% bound, and the truth misses it too.)
bool TermSelector::BestValid(Fit* best) {
  std::vector<size_t> by_score(cands_.size());
  for (size_t i = 0; i < by_score.size(); ++i) by_score[i] = i;
  std::stable_sort(by_score.begin(), by_score.end(),
                   [&](size_t a, size_t b) { return Score(cands_[a]) < Score(cands_[b]); });
  for (size_t i : by_score) {
    Fit& fit = cands_[i];
    if (!fit.ok) continue;
    Covariance(pts_, *points_, &fit);
    if (Valid(fit)) {
      *best = fit;
      return true;
    }
  }
  return false;
}

Fit TermSelector::BestSingleTerm() {
  Fit best;
  bool have = false;
  for (int k = 0; k < kPowerTerms; ++k) {
    Fit g = start_;
    for (int j = 0; j < kPowerTerms; ++j) g.on[j] = j == k;
    g.on[kFilterT] = model_filter_ && g.on[kN_deg_rt_h];
    Fit fit = Solve(pts_, *points_, g);
    Covariance(pts_, *points_, &fit);
    if (fit.ok && (!have || fit.chi2 < best.chi2)) {
      best = fit;
      have = true;
    }
  }
  return best;
}

}  // namespace gyrocal::noise_fit_detail
