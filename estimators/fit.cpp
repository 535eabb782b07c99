#include "estimators/fit.h"

#include <ceres/ceres.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <memory>

#include "calib/error.h"
#include "calib/simulate.h"
#include "calib/thermal_lag.h"
#include "calib/triad.h"
#include "calib/units.h"
#include "estimators/allan_analysis.h"
#include "estimators/equipment_budget.h"
#include "estimators/fit_checks.h"
#include "estimators/noise_model.h"
#include "estimators/residuals.h"
#include "estimators/solver_log.h"
#include "estimators/state_space_whitening.h"
#include "estimators/term_selection.h"

namespace gyrocal {

bool FitOptions::IsValid(std::string* why) const {
  // Below one sigma the loss down-weights the noise itself; a huge scale is
  // no loss at all (and 1e-300 ended in the solver's failure report).
  if (!(loss_scale >= 1 && loss_scale <= 1e3)) {
    *why = "the robust loss scale is " + MessageNumber(loss_scale) +
           " sigmas: give 1 to 1000 (below 1 it down-weights the noise itself; --loss none for no robust loss)";
    return false;
  }
  if (max_iterations < 1) {
    *why = "max_iterations must be at least 1";
    return false;
  }
  return true;
}

namespace {

using CostList = std::vector<std::unique_ptr<ceres::CostFunction>>;

// All the bins' whitened residuals in one cost, for correlated bins: each
// bin's raw residual and Jacobian row once (autodiff through the one model),
// then W applied to the residual vector and to each Jacobian column, W the
// dense lower-triangular whitening or, for a long campaign, the Kalman
// filter of state_space_whitening.h. (One cost per whitened row would
// evaluate the model for every bin of every row: bins^2 / 2 times.)
class CorrelatedResiduals : public ceres::CostFunction {
 public:
  CorrelatedResiduals(const std::vector<Bin>& bins, const Whitening& W, double T_ref_C, double full_scale_deg_h)
      : whitening_(W) {
    for (const Bin& b : bins)
      raw_.emplace_back(WhitenedBinResidual::Create({{&b, 1.0}}, T_ref_C, full_scale_deg_h));
    set_num_residuals(static_cast<int>(bins.size()));
    *mutable_parameter_block_sizes() = {kSfSize, kBiasSize, kMisSize};
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int n = num_residuals();
    const int sizes[3] = {kSfSize, kBiasSize, kMisSize};
    Eigen::VectorXd e(n);
    Eigen::MatrixXd J(n, kSfSize + kBiasSize + kMisSize);
    double row[kSfSize + kBiasSize + kMisSize];
    double* row_blocks[3] = {row, row + kSfSize, row + kSfSize + kBiasSize};
    for (int i = 0; i < n; ++i) {
      if (!raw_[i]->Evaluate(parameters, &e(i), jacobians ? row_blocks : nullptr)) return false;
      if (jacobians) J.row(i) = Eigen::Map<const Eigen::RowVectorXd>(row, J.cols());
    }
    Eigen::Map<Eigen::VectorXd>(residuals, n) = Whiten(e);
    if (!jacobians) return true;
    const Eigen::MatrixXd Jw = Whiten(J);
    for (int b = 0, col = 0; b < 3; col += sizes[b], ++b)
      if (jacobians[b])
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(jacobians[b], n, sizes[b]) =
            Jw.middleCols(col, sizes[b]);
    return true;
  }

 private:
  Eigen::MatrixXd Whiten(const Eigen::MatrixXd& x) const {
    if (whitening_.structural) return whitening_.structural->Apply(x);
    return whitening_.W.triangularView<Eigen::Lower>() * x;
  }
  const Whitening whitening_;
  std::vector<std::unique_ptr<ceres::CostFunction>> raw_;
};

// The whitened residuals: one cost per bin (its residual over its sigma)
// for independent bins, one cost for all of them for correlated ones.
CostList BuildResiduals(const std::vector<Bin>& bins, const Whitening& W, double T_ref_C,
                        double full_scale_deg_h) {
  CostList costs;
  if (!W.diagonal()) {
    costs.emplace_back(new CorrelatedResiduals(bins, W, T_ref_C, full_scale_deg_h));
    return costs;
  }
  for (size_t i = 0; i < bins.size(); ++i)
    costs.emplace_back(WhitenedBinResidual::Create({{&bins[i], W.inv_sigma(static_cast<Eigen::Index>(i))}}, T_ref_C,
                                                   full_scale_deg_h));
  return costs;
}

// Whitened residuals and their Jacobian (columns in kParams order, model
// units) at the given parameters.
void Evaluate(const CostList& costs, const ModelBlocks& p, Eigen::VectorXd* r, Eigen::MatrixXd* J) {
  int n = 0;
  for (const auto& c : costs) n += c->num_residuals();
  r->resize(n);
  if (J) J->setZero(n, kNumParams);
  const double* params[3] = {p.sf, p.bias, p.mis};
  std::vector<double> j_sf, j_bias, j_mis;
  for (int at = 0, c = 0; c < static_cast<int>(costs.size()); at += costs[c]->num_residuals(), ++c) {
    const int m = costs[c]->num_residuals();
    j_sf.resize(m * kSfSize);
    j_bias.resize(m * kBiasSize);
    j_mis.resize(m * kMisSize);
    double* jac[3] = {j_sf.data(), j_bias.data(), j_mis.data()};
    costs[c]->Evaluate(params, r->data() + at, J ? jac : nullptr);
    if (!J) continue;
    for (int i = 0; i < m; ++i)
      for (int k = 0; k < kNumParams; ++k) {
        const ParamInfo& info = kParams[k];
        const int size = info.block == Block::kScaleFactor ? int{kSfSize} : info.block == Block::kBias ? int{kBiasSize} : int{kMisSize};
        const double* blk = info.block == Block::kScaleFactor ? jac[0] : info.block == Block::kBias ? jac[1] : jac[2];
        (*J)(at + i, k) = blk[i * size + info.index];
      }
  }
}

ModelBlocks StartBlocks(const Spec* nominal) { return nominal ? nominal->Blocks() : ModelBlocks{}; }

}  // namespace

namespace {

// Covariance (file units) of the parameters `cand` from the whitened
// Jacobian J (file units), or false when a column is zero or a combination of
// the others.
bool CandidateCovariance(const Eigen::MatrixXd& J, const std::vector<int>& cand, Eigen::MatrixXd* C) {
  const int m = static_cast<int>(cand.size());
  if (J.rows() < m) return false;
  Eigen::MatrixXd Jc(J.rows(), m);
  Eigen::VectorXd norm(m);
  for (int c = 0; c < m; ++c) {
    norm(c) = J.col(cand[c]).norm();
    if (!(norm(c) > 0)) return false;
    Jc.col(c) = J.col(cand[c]) / norm(c);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jc, Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  if (!(s(m - 1) > 1e-9 * s(0))) return false;
  const Eigen::MatrixXd V = svd.matrixV();
  *C = norm.cwiseInverse().asDiagonal() * (V * s.cwiseInverse().cwiseAbs2().asDiagonal() * V.transpose()) *
       norm.cwiseInverse().asDiagonal();
  return true;
}

}  // namespace

// Admitting a parameter may multiply an admitted one's 1-sigma by at most
// this: a larger factor means it is nearly a combination of them, told apart
// only by weak second-order effects whose linearized sigma does not hold. (In
// a pure rate table the misalignment reaches eps_K only through the cos loss
// and the Earth rate; admitting it would spread eps_K along that valley.)
constexpr double kMaxSigmaInflation = 10.0;

// The covariance C of `cand` (the admitted parameters, then one more) when
// the candidate keeps the problem full rank, every sigma inside its
// plausible range, and no admitted sigma inflated past kMaxSigmaInflation.
bool Admissible(const Eigen::MatrixXd& J, const std::vector<int>& cand, const Eigen::MatrixXd& admitted_C, Grade grade,
                Eigen::MatrixXd* C) {
  if (!CandidateCovariance(J, cand, C)) return false;
  for (size_t c = 0; c < cand.size(); ++c) {
    const double sigma = std::sqrt((*C)(c, c));
    if (!(sigma <= PlausibleAbs(cand[c], grade))) return false;
    if (c + 1 < cand.size() && !(sigma <= kMaxSigmaInflation * std::sqrt(admitted_C(c, c)))) return false;
  }
  return true;
}

Identification Identify(const Eigen::MatrixXd& J_model, const std::array<bool, kParams.size()>& allowed, Grade grade) {
  // In file units a column is d r / d(file value) = d r / d(model value) * file_to_model.
  Eigen::MatrixXd J = J_model;
  for (int k = 0; k < kNumParams; ++k) J.col(k) *= kParams[k].file_to_model;
  // Best determined first: at each step admit, of the admissible parameters,
  // the one with the smallest sigma / plausible range. (In a plan of
  // misalignment stations eps_K is a combination of theta_x and theta_y; the
  // thetas, far better determined, go in first and eps_K stays out.)
  Identification id;
  std::vector<bool> tried(kNumParams, false);
  for (int k = 0; k < kNumParams; ++k) tried[k] = !allowed[k];
  for (;;) {
    int best = -1;
    double best_ratio = 0;
    Eigen::MatrixXd best_C;
    for (int k = 0; k < kNumParams; ++k) {
      if (tried[k]) continue;
      std::vector<int> cand = id.determined;
      cand.push_back(k);
      Eigen::MatrixXd C;
      if (!Admissible(J, cand, id.covariance, grade, &C)) continue;
      const double ratio = std::sqrt(C(cand.size() - 1, cand.size() - 1)) / PlausibleAbs(k, grade);
      if (best < 0 || ratio < best_ratio) {
        best = k;
        best_ratio = ratio;
        best_C = C;
      }
    }
    if (best < 0) break;
    tried[best] = true;
    id.determined.push_back(best);
    id.covariance = best_C;
  }
  // Report in kParams order.
  std::vector<int> order(id.determined.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return id.determined[a] < id.determined[b]; });
  std::vector<int> sorted;
  Eigen::MatrixXd C(order.size(), order.size());
  for (size_t a = 0; a < order.size(); ++a) {
    sorted.push_back(id.determined[order[a]]);
    for (size_t b = 0; b < order.size(); ++b) C(a, b) = id.covariance(order[a], order[b]);
  }
  id.determined = sorted;
  id.covariance = C;
  for (int k : id.determined) id.is_determined[k] = true;
  return id;
}

namespace {

// Solves with the parameters of `id` free and the others held where they
// are. Returns the Ceres summary.
ceres::Solver::Summary Solve(const CostList& costs, const Identification& id, const FitOptions& options,
                             ModelBlocks* p, Eigen::MatrixXd* covariance_file_units) {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (const auto& cost : costs) problem.AddResidualBlock(cost.get(), nullptr, p->sf, p->bias, p->mis);
  // Parameters the data cannot determine are held constant: the problem is
  // then full rank, and they keep their nominal values.
  for (Block b : {Block::kScaleFactor, Block::kBias, Block::kMisalignment}) {
    double* blk = p->Block(b);
    const int size = b == Block::kScaleFactor ? int{kSfSize} : b == Block::kBias ? int{kBiasSize} : int{kMisSize};
    std::vector<int> held;
    for (int k = 0; k < kNumParams; ++k)
      if (kParams[k].block == b && !id.is_determined[k]) held.push_back(kParams[k].index);
    if (static_cast<int>(held.size()) == size)
      problem.SetParameterBlockConstant(blk);
    else if (!held.empty())
      problem.SetManifold(blk, new ceres::SubsetManifold(size, held));
  }
  QuietSolverLog();
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  covariance_file_units->setZero(kNumParams, kNumParams);
  if (!summary.IsSolutionUsable() || id.determined.empty()) return summary;
  // The covariance from the whitened Jacobian at the solution, its columns
  // normalized before the SVD (as Identify does): Ceres' own covariance
  // refuses the wide range of column scales of a low-noise gyro.
  Eigen::VectorXd r;
  Eigen::MatrixXd J, C;
  Evaluate(costs, *p, &r, &J);
  for (int k = 0; k < kNumParams; ++k) J.col(k) *= kParams[k].file_to_model;
  if (!CandidateCovariance(J, id.determined, &C)) {
    summary.termination_type = ceres::FAILURE;
    summary.message = "covariance could not be computed (singular problem)";
    return summary;
  }
  for (size_t i = 0; i < id.determined.size(); ++i)
    for (size_t j = 0; j < id.determined.size(); ++j)
      (*covariance_file_units)(id.determined[i], id.determined[j]) = C(i, j);
  return summary;
}

// d rho / d s of the robust loss at s = z^2 (Ceres' HuberLoss and
// CauchyLoss of scale a): the weight that makes least squares stationary
// where the robust cost is.
double RobustWeight(double z, const FitOptions& options) {
  const double a = options.loss_scale, x = std::abs(z);
  return options.loss == FitOptions::Loss::kHuber ? (x <= a ? 1.0 : a / x) : 1.0 / (1.0 + x * x / (a * a));
}

// The bins' covariance with bin i counted 1 / w_i times as noisy (D^-1/2 S
// D^-1/2): its correlations with the others kept, its weight in the fit w_i.
BinCovariance Downweighted(const BinCovariance& cov, const Eigen::VectorXd& w) {
  BinCovariance out = cov;
  out.diag = cov.diag.cwiseQuotient(w);
  if (cov.full.size() != 0) {
    const Eigen::VectorXd s = w.cwiseSqrt().cwiseInverse();
    out.full = s.asDiagonal() * cov.full * s.asDiagonal();
  }
  out.entry = nullptr;
  return out;
}

// Sample-weighted combination of the bins of each station, and its variance
// from the bin covariance.
struct StationMean {
  int station;
  std::vector<int> bins;
  Eigen::VectorXd weights;
};
std::vector<StationMean> StationMeans(const std::vector<Bin>& bins) {
  std::vector<StationMean> out;
  for (int i = 0; i < static_cast<int>(bins.size()); ++i) {
    if (out.empty() || out.back().station != bins[i].station) out.push_back({bins[i].station, {}, {}});
    out.back().bins.push_back(i);
  }
  for (auto& s : out) {
    double total = 0;
    for (int i : s.bins) total += bins[i].samples;
    s.weights.resize(s.bins.size());
    for (size_t k = 0; k < s.bins.size(); ++k) s.weights(k) = bins[s.bins[k]].samples / total;
  }
  return out;
}
double CombinedCovariance(const StationMean& a, const StationMean& b, const BinCovariance& cov) {
  // A long campaign's covariance in state-space form: pairs of long stations
  // through the filter's adjoint, O(bins), instead of every pair of bins.
  const double pairs = static_cast<double>(a.bins.size()) * static_cast<double>(b.bins.size());
  if (cov.structural && pairs > 4.0 * static_cast<double>(cov.diag.size())) {
    Eigen::VectorXd wa = Eigen::VectorXd::Zero(cov.diag.size()), wb = wa;
    for (size_t i = 0; i < a.bins.size(); ++i) wa(a.bins[i]) = a.weights(i);
    for (size_t j = 0; j < b.bins.size(); ++j) wb(b.bins[j]) = b.weights(j);
    return cov.structural->Adjoint(wa).dot(cov.structural->Adjoint(wb));
  }
  double c = 0;
  for (size_t i = 0; i < a.bins.size(); ++i)
    for (size_t j = 0; j < b.bins.size(); ++j) c += a.weights(i) * b.weights(j) * cov.at(a.bins[i], b.bins[j]);
  return c;
}

}  // namespace

namespace {

// Decides what is determined at the start, solves, and decides again at the
// solution; repeats while the decision changes (the model is close to
// linear, so this settles at once). The solver starts from `initial`;
// undetermined parameters go back to the start (nominal) values. False when
// the solver fails.
// True when the model is curved over the parameter's 1-sigma: the
// second-order change of the whitened residuals, |r(p + s) + r(p - s) -
// 2 r(p)| / 2, exceeds one noise sigma, so its linearized sigma does not hold.
// r0 is r(p).
// (A misalignment a rate table sees only through the Earth rate near 0 and
// through the cos loss, quadratic in it, away from 0.)
bool CurvedOverItsSigma(const CostList& costs, const ModelBlocks& p, const Eigen::VectorXd& r0, int k,
                        double sigma_file) {
  const double step = sigma_file * kParams[k].file_to_model;
  ModelBlocks up = p, down = p;
  up.Block(kParams[k].block)[kParams[k].index] += step;
  down.Block(kParams[k].block)[kParams[k].index] -= step;
  Eigen::VectorXd r_up, r_down;
  Evaluate(costs, up, &r_up, nullptr);
  Evaluate(costs, down, &r_down, nullptr);
  return 0.5 * (r_up + r_down - 2.0 * r0).norm() > 1.0;
}

// Identify at p, leaving out the parameters the model is curved over.
Identification IdentifyAt(const CostList& costs, const ModelBlocks& p, std::array<bool, kParams.size()> allowed,
                          Grade grade) {
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  Evaluate(costs, p, &r, &J);
  for (;;) {
    const Identification id = Identify(J, allowed, grade);
    int curved = -1;
    for (size_t a = 0; a < id.determined.size() && curved < 0; ++a)
      if (CurvedOverItsSigma(costs, p, r, id.determined[a], std::sqrt(id.covariance(a, a))))
        curved = id.determined[a];
    if (curved < 0) return id;
    allowed[curved] = false;
  }
}

bool SolveIdentified(const CostList& costs, const ModelBlocks& start, const ModelBlocks& initial,
                     const std::array<bool, kParams.size()>& allowed, const FitOptions& options, Grade grade,
                     FitResult* res, Eigen::MatrixXd* cov_file) {
  res->blocks = initial;
  for (int pass = 0; pass < 4; ++pass) {
    const Identification id = IdentifyAt(costs, res->blocks, allowed, grade);
    if (pass > 0 && id.determined == res->id.determined) break;
    res->id = id;
    ModelBlocks p = res->blocks;
    for (int k = 0; k < kNumParams; ++k)
      if (!id.is_determined[k])
        p.Block(kParams[k].block)[kParams[k].index] = start.Block(kParams[k].block)[kParams[k].index];
    const ceres::Solver::Summary summary = Solve(costs, id, options, &p, cov_file);
    res->solver_report = summary.BriefReport();
    res->converged = summary.termination_type == ceres::CONVERGENCE && summary.IsSolutionUsable();
    if (summary.termination_type == ceres::FAILURE || !summary.IsSolutionUsable()) {
      res->solver_report += ": " + summary.message;
      return false;
    }
    // At the iteration limit the decision is made again where the solver got
    // to: a parameter determined only at the start (a misalignment seen
    // through the Earth rate) may not be there.
    res->blocks = p;
  }
  return res->converged;
}

// chi^2 of the whitened residuals r at the solution, the inflation it calls
// for, and the sigmas and covariance of the determined parameters.
void SetUncertainty(const Eigen::VectorXd& r, const Eigen::MatrixXd& cov_file, const FitOptions& options,
                    FitResult* res) {
  res->residuals = static_cast<int>(r.size());
  res->chi2 = r.squaredNorm();
  res->dof = res->residuals - static_cast<int>(res->id.determined.size());
  if (options.inflate_on_bad_chi2 && res->dof > 0) {
    const double per_dof = res->chi2 / res->dof;
    if (Chi2BeyondNoise(res->chi2, res->dof)) res->sigma_scale = std::sqrt(per_dof);
  }
  const double s = res->sigma_scale;
  for (int k = 0; k < kNumParams; ++k)
    if (res->id.is_determined[k]) res->sigma[k] = std::sqrt(cov_file(k, k)) * s;
  const int m = static_cast<int>(res->id.determined.size());
  res->id.covariance.resize(m, m);
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b)
      res->id.covariance(a, b) = cov_file(res->id.determined[a], res->id.determined[b]) * s * s;
}

// The temperatures a bin covered (its line: mean -/+ sqrt(3) RMS spread,
// the ends of a straight ramp) joined into span.
static void TakeBinTemperatures(const Bin& b, std::optional<std::array<double, 2>>* span) {
  const double half = std::sqrt(3.0) * b.temp_spread_C, lo = b.temp_mean_C - half, hi = b.temp_mean_C + half;
  if (!*span) *span = std::array<double, 2>{lo, hi};
  (**span)[0] = std::min((**span)[0], lo);
  (**span)[1] = std::max((**span)[1], hi);
}

// A station's bins in up to kTempSegments runs of consecutive bins, each
// with its sample-weighted residual, temperature and rate, and the residual's
// 1-sigma from the bins' covariance (as the station's own).
static std::vector<StationFitRow::TempSegment> TempSegments(const StationMean& s, const std::vector<Bin>& bins,
                                                            const Eigen::VectorXd& e, const BinCovariance& bin_cov) {
  std::vector<StationFitRow::TempSegment> out;
  const int n = static_cast<int>(s.bins.size()), parts = std::min(n, kTempSegments);
  if (n < 2) return out;
  for (int p = 0; p < parts; ++p) {
    StationMean g{s.station, {}, {}};
    for (int k = p * n / parts; k < (p + 1) * n / parts; ++k) g.bins.push_back(s.bins[k]);
    double total = 0;
    for (int i : g.bins) total += static_cast<double>(bins[i].samples);
    g.weights.resize(static_cast<Eigen::Index>(g.bins.size()));
    StationFitRow::TempSegment seg;
    seg.bins = static_cast<int>(g.bins.size());
    for (size_t k = 0; k < g.bins.size(); ++k) {
      const Bin& b = bins[g.bins[k]];
      g.weights(static_cast<Eigen::Index>(k)) = static_cast<double>(b.samples) / total;
      seg.residual_deg_h += g.weights(k) * e(g.bins[k]);
      seg.temp_C += g.weights(k) * b.temp_mean_C;
      seg.temp_rate_C_per_min += g.weights(k) * b.dTdt_C_per_min;
    }
    seg.sigma_deg_h = std::sqrt(CombinedCovariance(g, g, bin_cov));
    out.push_back(seg);
  }
  return out;
}

// Per-station residuals (measured - model, sample-weighted over the
// station's bins).
std::vector<StationResidual> StationResiduals(const Plan& plan, const std::vector<Bin>& bins,
                                              const BinCovariance& bin_cov, const FitResult& res, double T_ref_C,
                                              double full_scale_deg_h) {
  Eigen::VectorXd e(bins.size());
  for (size_t i = 0; i < bins.size(); ++i)
    e(i) = bins[i].mean_output_deg_h -
           PredictBin_deg_h(res.blocks.sf, res.blocks.bias, res.blocks.mis, bins[i], T_ref_C, full_scale_deg_h);
  std::vector<StationResidual> out;
  for (const StationMean& s : StationMeans(bins)) {
    StationResidual sr;
    const Station& st = plan.stations[s.station];
    sr.id = st.id;
    sr.bins = static_cast<int>(s.bins.size());
    sr.table_rate_deg_s = st.table_rate_deg_s;
    sr.rate_table = std::abs(st.C_L_RA0.col(2).dot(st.table_axis_L)) > 0.999 && st.table_rate_deg_s != 0.0;
    for (size_t k = 0; k < s.bins.size(); ++k) {
      sr.residual_deg_h += s.weights(k) * e(s.bins[k]);
      const Bin& b = bins[s.bins[k]];
      sr.temp_C += s.weights(k) * b.temp_mean_C;
      sr.reference_rate_deg_h += s.weights(k) * b.omega_RA_deg_h(2);
      ModelConditions c;
      c.dT_C = b.temp_mean_C - T_ref_C;
      c.dTdt_C_per_min = b.dTdt_C_per_min;
      sr.model_bias_deg_h += s.weights(k) * Drift_deg_h(res.blocks.bias, c);
      sr.temp_rate_C_per_min += s.weights(k) * b.dTdt_C_per_min;
      TakeBinTemperatures(b, &sr.temp_span_C);
    }
    if (sr.temp_span_C && (*sr.temp_span_C)[1] == (*sr.temp_span_C)[0]) sr.temp_span_C.reset();
    if (sr.temp_span_C) sr.temp_segments = TempSegments(s, bins, e, bin_cov);
    sr.normalized = sr.residual_deg_h / std::sqrt(CombinedCovariance(s, s, bin_cov));
    out.push_back(sr);
  }
  return out;
}

// The start of the fit: the nominal values, with the held terms at their
// given values; and which terms the fit may estimate.
ModelBlocks StartWithHeldTerms(const Spec* nominal, const FitOptions& options, std::array<bool, kParams.size()>* allowed,
                               std::array<bool, kParams.size()>* fixed) {
  ModelBlocks start = StartBlocks(nominal);
  for (int k = 0; k < kNumParams; ++k) {
    const TermSetting& t = options.terms[k];
    (*fixed)[k] = t.mode == TermMode::kFixed;
    (*allowed)[k] = !(*fixed)[k] && t.mode != TermMode::kOff;
    if ((*fixed)[k] && t.value) start.Block(kParams[k].block)[kParams[k].index] = *t.value * kParams[k].file_to_model;
  }
  return start;
}

// Updates the tests of the optional terms this fit estimated (file units).
// The test is against zero, the gyro without the term: a nominal's value
// tested against would drop a term the data show at its nominal.
void RecordTests(const FitOptions& options, FitResult* res) {
  for (int k = kNumCoreParams; k < kNumParams; ++k) {
    if (options.terms[k].mode != TermMode::kAuto || !res->sigma[k]) continue;
    TermTest& t = res->tests[k];
    t.tested = true;
    t.value = FileValue(res->blocks, k);
    t.sigma = *res->sigma[k];
    t.z = t.value / t.sigma;
  }
}

// The tested term with the smallest z^2 below the test's threshold, or -1.
int LeastSignificantTerm(const FitResult& res) {
  int least = -1;
  double least_z2 = kTermTestChi2;
  for (int k = kNumCoreParams; k < kNumParams; ++k) {
    const TermTest& t = res.tests[k];
    if (!t.tested || t.dropped || !res.sigma[k]) continue;
    if (t.z * t.z < least_z2) {
      least = k;
      least_z2 = t.z * t.z;
    }
  }
  return least;
}

}  // namespace

namespace {

// The fit over bins of covariance bin_cov: whitened residuals, the
// backward elimination of the optional terms (term_selection.h), the
// uncertainty and the per-station residuals.
FitResult FitWithCovariance(const Plan& plan, const std::vector<Bin>& bins, const BinCovariance& bin_cov,
                            const Spec* nominal, double T_ref_C, double full_scale_deg_h, const FitOptions& options) {
  const CostList costs = BuildResiduals(bins, WhiteningOf(bin_cov), T_ref_C, full_scale_deg_h);
  std::array<bool, kParams.size()> allowed{}, fixed{};
  // Where undetermined terms are held; a dropped term joins them at 0.
  ModelBlocks start = StartWithHeldTerms(nominal, options, &allowed, &fixed);
  FitResult res;
  Eigen::MatrixXd cov_file;
  Eigen::VectorXd r;
  ModelBlocks initial = start;
  for (std::array<TermTest, kParams.size()> tests{};;) {
    FitResult next;
    next.tests = tests;
    next.fixed = fixed;
    for (int j = 0; j < kNumParams; ++j) next.off[j] = options.terms[j].mode == TermMode::kOff;
    if (!SolveIdentified(costs, start, initial, allowed, options, plan.grade, &next, &cov_file)) return next;
    res = std::move(next);
    Evaluate(costs, res.blocks, &r, nullptr);
    SetUncertainty(r, cov_file, options, &res);
    RecordTests(options, &res);
    const int k = options.select_terms ? LeastSignificantTerm(res) : -1;
    if (k < 0) break;
    tests = res.tests;
    tests[k].dropped = true;
    allowed[k] = false;
    start.Block(kParams[k].block)[kParams[k].index] = 0.0;  // the model the test accepted
    initial = res.blocks;  // the next fit starts near its solution
  }
  res.stations = StationResiduals(plan, bins, bin_cov, res, T_ref_C, full_scale_deg_h);
  return res;
}

// Each bin's residual over its own sigma (the bins' marginal one): what the
// robust loss weighs, so that one station's fault stays in that station
// (whitened residuals mix the bins that noise correlates).
Eigen::VectorXd BinZ(const std::vector<Bin>& bins, const BinCovariance& cov, const FitResult& res, double T_ref_C,
                     double full_scale_deg_h) {
  Eigen::VectorXd z(static_cast<Eigen::Index>(bins.size()));
  for (size_t i = 0; i < bins.size(); ++i)
    z(i) = (bins[i].mean_output_deg_h -
            PredictBin_deg_h(res.blocks.sf, res.blocks.bias, res.blocks.mis, bins[i], T_ref_C, full_scale_deg_h)) /
           std::sqrt(cov.diag(i));
  return z;
}

// The robust loss by iteratively reweighted least squares over the bins:
// weights from each bin's own z (BinZ), the bins' covariance scaled by them
// (Downweighted) and the whitened fit repeated until the weights settle. A
// station is down-weighted when one of its bins lies beyond the loss scale.
FitResult FitRobustly(const Plan& plan, const std::vector<Bin>& bins, const BinCovariance& bin_cov,
                      const Spec* nominal, double T_ref_C, double full_scale_deg_h, const FitOptions& options) {
  FitOptions plain = options;
  plain.loss = FitOptions::Loss::kNone;
  Eigen::VectorXd w = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(bins.size())), z;
  FitResult res;
  for (int pass = 0; pass < 50; ++pass) {
    res = FitWithCovariance(plan, bins, Downweighted(bin_cov, w), nominal, T_ref_C, full_scale_deg_h, plain);
    if (!res.converged) return res;
    z = BinZ(bins, bin_cov, res, T_ref_C, full_scale_deg_h);
    Eigen::VectorXd next(w.size());
    for (Eigen::Index i = 0; i < w.size(); ++i) next(i) = RobustWeight(z(i), options);
    const double change = (next - w).cwiseAbs().maxCoeff();
    w = next;
    if (change < 1e-8) break;
  }
  for (StationResidual& sr : res.stations)
    for (size_t i = 0; i < bins.size(); ++i)
      if (plan.stations[bins[i].station].id == sr.id && std::abs(z(static_cast<Eigen::Index>(i))) > options.loss_scale)
        sr.downweighted = true;
  return res;
}

}  // namespace

FitResult FitBins(const Plan& plan, const std::vector<Bin>& bins, const Spec* nominal, double T_ref_C,
                  double full_scale_deg_h, const FitOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  if (bins.empty()) throw Error(plan.path, 0, "no observations to fit");
  const std::vector<std::string> ids = plan.StationIds();
  std::optional<NoiseTerms> noise = options.noise_model;
  if (!noise && nominal) noise = NoiseOf(*nominal);
  const BinCovariance bin_cov = CovarianceOfBins(bins, noise, ids);
  if (bin_cov.structural && options.loss != FitOptions::Loss::kNone)
    throw Error(std::to_string(bins.size()) + " correlated bins: the robust loss needs at most " +
                std::to_string(kMaxDenseBins) + " (use longer bins, --bin-s)");
  FitResult res = options.loss == FitOptions::Loss::kNone
                      ? FitWithCovariance(plan, bins, bin_cov, nominal, T_ref_C, full_scale_deg_h, options)
                      : FitRobustly(plan, bins, bin_cov, nominal, T_ref_C, full_scale_deg_h, options);
  if (!res.converged) return res;
  res.noise_model = options.noise_model ? options.noise_model_source
                    : nominal ? "the nominal spec's noise terms"
                              : "the scatter inside the bins (white noise)";
  if (noise) res.noise_model += " (white and quantization within each bin; Gauss-Markov, bias instability, rate random walk and ramp correlating every bin)";
  res.ieee952 = Ieee952FromBins(plan, bins, bin_cov, T_ref_C);
  res.hysteresis = HysteresisFromBins(plan, bins, bin_cov, res, T_ref_C, full_scale_deg_h);
  return res;
}

void RawResidualsAndJacobian(const std::vector<Bin>& bins, const FitResult& fit, double T_ref_C,
                             double full_scale_deg_h, Eigen::VectorXd* r, Eigen::MatrixXd* J) {
  const int n = static_cast<int>(bins.size()), m = static_cast<int>(fit.id.determined.size());
  auto predict = [&](const ModelBlocks& p, int i) {
    return PredictBin_deg_h(p.sf, p.bias, p.mis, bins[i], T_ref_C, full_scale_deg_h);
  };
  r->resize(n);
  J->resize(n, m);
  for (int i = 0; i < n; ++i) (*r)(i) = bins[i].mean_output_deg_h - predict(fit.blocks, i);
  for (int a = 0; a < m; ++a) {
    const int k = fit.id.determined[a];
    const double step = (fit.sigma[k] ? *fit.sigma[k] : 1.0);  // file units; the model is near linear
    ModelBlocks up = fit.blocks, down = fit.blocks;
    up.Block(kParams[k].block)[kParams[k].index] += step * kParams[k].file_to_model;
    down.Block(kParams[k].block)[kParams[k].index] -= step * kParams[k].file_to_model;
    for (int i = 0; i < n; ++i) (*J)(i, a) = (predict(up, i) - predict(down, i)) / (2 * step);
  }
}

double FullScaleFor_deg_s(const Plan& plan, const Spec* spec) {
  if (spec && spec->full_scale_deg_s) return *spec->full_scale_deg_s;
  double fs = 0;
  for (const auto& st : plan.stations) fs = std::max(fs, std::abs(st.table_rate_deg_s));
  return fs > 0 ? fs : 1.0;
}

namespace {

void SigmasOf(const Identification& id, std::array<std::optional<double>, kParams.size()>* sigma) {
  for (size_t a = 0; a < id.determined.size(); ++a) (*sigma)[id.determined[a]] = std::sqrt(id.covariance(a, a));
}

}  // namespace

namespace {

// The least tau (octaves from 0.01 s to 1e6 s) where term k's Allan
// variance exceeds that of every shorter-tau term (Q, N, B below it), or
// none.
std::optional<double> TauWhereTermShows_s(const NoiseTerms& t, NoiseIndex k) {
  for (double tau = 0.01; tau < 1e6; tau *= 2) {
    double below = 0;
    for (int j = kQ_arcsec; j < k; ++j) below += TermAvar_deg_h2(t, static_cast<NoiseIndex>(j), tau);
    if (TermAvar_deg_h2(t, k, tau) > below) return tau;
  }
  return std::nullopt;
}

// " (bounded by X UNIT)" where the simulated run gives a bound, else "".
std::string BoundText(const Estimate& e, int k) {
  if (!e.upper_bound) return "";
  char text[80];
  std::snprintf(text, sizeof text, " (bounded by %.3g %s)", *e.upper_bound, kNoise[k].unit);
  return text;
}

// The longest tau the fit's Allan analysis of the plan's longest allan
// station reaches: its last averaging factor (the analysis' own choice, an
// octave's) at the plan's rate; 0 without one. Not half the station: a
// 10 000 s station at 20 Hz is analysed to 3277 s, not 5000 s.
double AllanReach_s(const Plan& plan) {
  int64_t n = 0;
  for (const Station& st : plan.stations)
    if (st.allan) n = std::max<int64_t>(n, st.num_samples - std::llround(st.settle_s * plan.sample_rate_hz));
  if (n < 3) return 0;
  const double tau0_s = 1.0 / plan.sample_rate_hz;
  std::vector<std::string> warnings;
  const std::vector<int64_t> ms = ChooseAveragingFactors(AllanAnalysisOptions{}, n, tau0_s, &warnings);
  return ms.empty() ? 0 : static_cast<double>(ms.back()) * tau0_s;
}

// A term the simulated run of the allan station does not determine is never
// "reached", whatever its tau says: the line gives the run's bound instead.
std::vector<std::string> NoiseReach(const Plan& plan, const Spec& spec,
                                    const std::optional<std::array<Estimate, kNoiseSize>>& simulated) {
  const double reach_s = AllanReach_s(plan);
  const NoiseTerms t = NoiseOf(spec);
  std::vector<std::string> out;
  for (NoiseIndex k : {kB_deg_h, kK_deg_h_rt_h, kR_deg_h2}) {
    if (!(t[k] > 0)) continue;
    const std::optional<double> tau = TauWhereTermShows_s(t, k);
    char text[240];
    if (!tau)
      std::snprintf(text, sizeof text, "%s: never stands over the terms below it", kNoise[k].key);
    else if (reach_s <= 0)
      std::snprintf(text, sizeof text, "%s shows only past about %.3g s; the plan has no allan station", kNoise[k].key,
                    *tau);
    else if (*tau <= reach_s && simulated && (*simulated)[k].undetermined)
      std::snprintf(text, sizeof text,
                    "%s shows only past about %.3g s; the longest allan station reaches %.3g s, but its simulated "
                    "run does not determine it%s: NOT reached",
                    kNoise[k].key, *tau, reach_s, BoundText((*simulated)[k], k).c_str());
    else
      std::snprintf(text, sizeof text, "%s shows only past about %.3g s; the longest allan station reaches %.3g s: %s",
                    kNoise[k].key, *tau, reach_s, *tau <= reach_s ? "reached" : "NOT reached");
    out.push_back(text);
  }
  return out;
}

// The equipment's shares of the sigmas the plan gives, and the combined ones.
// The shares of the terms a fit of the plan would hold without knowing them
// (docs/fit.md, held terms), as HeldTermsBudget moves them but by one
// Gauss-Newton step, not a refit: the whitened residuals of the exact model
// with the held term at +/-u, projected on the determined parameters'
// columns (plan check runs inside plan design's search: no solve per term).
std::vector<BudgetTerm> PredictedHeldShares(const CostList& costs, const Spec& spec, const Identification& id,
                                            const PlanCheck& check, Grade grade) {
  std::vector<BudgetTerm> out;
  if (id.determined.empty()) return out;
  const ModelBlocks p0 = spec.Blocks();
  Eigen::VectorXd r0, r;
  Eigen::MatrixXd J;
  Evaluate(costs, p0, &r0, &J);
  Eigen::MatrixXd Jd(J.rows(), static_cast<Eigen::Index>(id.determined.size()));
  for (size_t a = 0; a < id.determined.size(); ++a) Jd.col(static_cast<Eigen::Index>(a)) = J.col(id.determined[a]);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Jd);
  for (int k = 0; k < kNumParams; ++k) {
    const bool held = !id.is_determined[k] && !check.fixed[k] && !check.off[k] &&
                      (IsCoreParam(k) || spec.parameters[k].value != 0.0);
    if (!held) continue;
    const double u = HeldTermUncertainty(k, &spec, grade);
    std::array<Eigen::VectorXd, 2> step;
    for (int side = 0; side < 2; ++side) {
      ModelBlocks p = p0;
      p.Block(kParams[k].block)[kParams[k].index] += (side ? -u : u) * kParams[k].file_to_model;
      Evaluate(costs, p, &r, nullptr);
      step[side] = -qr.solve(Eigen::VectorXd(r - r0));  // model units, over id.determined
    }
    BudgetTerm t{std::string("held: ") + kParams[k].key, u, {}};
    bool moves = false;
    for (size_t a = 0; a < id.determined.size(); ++a) {
      const int j = id.determined[a];
      const double plus = step[0](static_cast<Eigen::Index>(a)) / kParams[j].file_to_model;
      const double minus = step[1](static_cast<Eigen::Index>(a)) / kParams[j].file_to_model;
      const double linear = 0.5 * (plus - minus), second = 0.5 * (plus + minus);
      t.shift[j] = std::copysign(std::hypot(linear, second), linear);
      moves = moves || std::abs(t.shift[j]) > 1e-3 * std::sqrt(id.covariance(a, a));
    }
    if (moves) out.push_back(t);
  }
  return out;
}

// The equipment's and the held terms' shares of the sigmas the plan gives,
// and the combined ones.
void AddTypeB(const Plan& plan, const Spec& spec, const ObservationOptions& options, const CostList& costs,
              const Identification& id, PlanCheck* out) {
  std::array<bool, kParams.size()> estimated{};
  for (int k = 0; k < kNumParams; ++k) estimated[k] = out->sigma[k].has_value();
  out->equipment = PredictedEquipmentBudget(plan, spec, options, estimated);
  const std::vector<BudgetTerm> held = PredictedHeldShares(costs, spec, id, *out, plan.grade);
  out->equipment.insert(out->equipment.end(), held.begin(), held.end());
  if (out->equipment.empty()) return;
  for (int k = 0; k < kNumParams; ++k) {
    if (!out->sigma[k]) continue;
    double sum2 = *out->sigma[k] * *out->sigma[k];
    for (const BudgetTerm& t : out->equipment) sum2 += t.shift[k] * t.shift[k];
    out->sigma_combined[k] = std::sqrt(sum2);
  }
}

}  // namespace

namespace {

// A chamber's log fits the lag with the rest: the predicted sigmas are the
// joint ones. The lag's whitened column by central differences of the
// lagged bins (the same whitening: it rests on the bins' noise, not their
// temperatures), appended to the determined parameters' columns (file
// units), and the normal matrix inverted with its columns normalized.
void AddLagToPrediction(const std::vector<Bin>& chamber_bins, const Whitening& W, const Spec& spec,
                        double full_scale_deg_h, std::array<std::optional<double>, kParams.size()>* sigma,
                        std::optional<double>* lag_sigma_s) {
  const double lag_s = spec.ThermalLag_s(), h = std::max(1.0, 0.01 * lag_s);
  const ModelBlocks p = spec.Blocks();
  Eigen::VectorXd r_up, r_down, r;
  Eigen::MatrixXd J;
  Evaluate(BuildResiduals(LaggedBins(chamber_bins, lag_s + h), W, spec.T_ref_C, full_scale_deg_h), p, &r_up, nullptr);
  Evaluate(BuildResiduals(LaggedBins(chamber_bins, std::max(0.0, lag_s - h)), W, spec.T_ref_C, full_scale_deg_h), p,
           &r_down, nullptr);
  Evaluate(BuildResiduals(LaggedBins(chamber_bins, lag_s), W, spec.T_ref_C, full_scale_deg_h), p, &r, &J);
  std::vector<int> det;
  for (int k = 0; k < kNumParams; ++k)
    if ((*sigma)[k]) det.push_back(k);
  const int m = static_cast<int>(det.size());
  Eigen::MatrixXd A(r.size(), m + 1);
  for (int a = 0; a < m; ++a) A.col(a) = J.col(det[a]) * kParams[det[a]].file_to_model;
  A.col(m) = (r_up - r_down) / (lag_s + h - std::max(0.0, lag_s - h));
  const Eigen::VectorXd scale = A.colwise().norm().transpose().cwiseMax(1e-300);
  const Eigen::MatrixXd An = A * scale.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd C = (An.transpose() * An).inverse();
  for (int a = 0; a < m; ++a) (*sigma)[det[a]] = std::sqrt(C(a, a)) / scale(a);
  if (std::isfinite(C(m, m)) && C(m, m) > 0) *lag_sigma_s = std::sqrt(C(m, m)) / scale(m);
}

}  // namespace

std::optional<std::array<Estimate, kNoiseSize>> PredictedNoise(const Plan& plan, const Spec& spec,
                                                               std::string* station) {
  const std::optional<AllanAnalysis> allan = PredictAllanStation(plan, spec, /*seed=*/1, station);
  if (!allan) return std::nullopt;
  return NoiseTermsWithBounds(allan->fit);
}

void RequireNoise(const Spec& nominal, const std::string& spec_path, int axis) {
  const NoiseTerms t = NoiseOf(nominal);
  if (std::any_of(t.value.begin(), t.value.end(), [](double v) { return v > 0; })) return;
  const std::string gyro = axis >= 0 ? std::string("gyro ") + kTriadAxisNames[axis] + ": " : "";
  throw Error(spec_path, 0,
              gyro + "the spec's noise terms are all zero or undetermined (a fitted spec whose plan had no allan "
                     "station?), so no sigma can be predicted: give the gyro's noise in the spec (N_deg_rt_h, the "
                     "datasheet's angle random walk, at least)");
}

PlanCheck CheckPlan(const Plan& plan, const Spec& spec, const ObservationOptions& options,
                    const TermSettings* term_settings) {
  const TermSettings& terms = term_settings ? *term_settings : plan.fit_terms;
  // The plan's temperatures are the chamber's: with the spec's lag the gyro
  // sees them lagged, whatever the log will hold.
  const std::vector<Bin> chamber_bins = PredictedBins(plan, options);
  const std::vector<Bin> bins = LaggedBins(chamber_bins, spec.ThermalLag_s());
  const std::vector<std::string> ids = plan.StationIds();
  const BinCovariance cov = CovarianceOfBins(bins, NoiseOf(spec), ids);
  const CostList costs =
      BuildResiduals(bins, WhiteningOf(cov), spec.T_ref_C, units::DegSToDegH(FullScaleFor_deg_s(plan, &spec)));
  PlanCheck out;
  out.bins = static_cast<int>(bins.size());
  std::array<bool, kParams.size()> all{}, expected{};
  for (int k = 0; k < kNumParams; ++k) {
    out.fixed[k] = terms[k].mode == TermMode::kFixed;
    out.off[k] = terms[k].mode == TermMode::kOff;
    all[k] = !out.fixed[k] && !out.off[k];
    expected[k] = all[k] && (IsCoreParam(k) || terms[k].mode == TermMode::kFree || spec.parameters[k].value != 0.0);
  }
  // The fit's own decisions (IdentifyAt: a parameter whose second-order
  // change is large against its sigma is undetermined, as in the fit).
  SigmasOf(IdentifyAt(costs, spec.Blocks(), all, plan.grade), &out.sigma_all_terms);
  const Identification expected_id = IdentifyAt(costs, spec.Blocks(), expected, plan.grade);
  SigmasOf(expected_id, &out.sigma);
  if (plan.temperature_source == TemperatureSource::kChamber && spec.ThermalLag_s() > 0)
    AddLagToPrediction(chamber_bins, WhiteningOf(cov), spec, units::DegSToDegH(FullScaleFor_deg_s(plan, &spec)),
                       &out.sigma, &out.thermal_lag_sigma_s);
  AddTypeB(plan, spec, options, costs, expected_id, &out);
  out.noise = PredictedNoise(plan, spec, &out.noise_station);
  out.noise_reach = NoiseReach(plan, spec, out.noise);
  return out;
}

namespace {

// The rate-table stations the IEEE 952 figures rest on (IRA along the table
// axis, a rate, at T_ref, no ramp), of one mount; left_out: those at others.
std::vector<StationMean> Ieee952Stations(const Plan& plan, const std::vector<Bin>& bins, double T_ref_C,
                                         int* left_out) {
  std::vector<StationMean> candidates;
  for (const StationMean& s : StationMeans(bins)) {
    const Station& st = plan.stations[s.station];
    const bool along_axis = std::abs(st.C_L_RA0.col(2).dot(st.table_axis_L)) > 0.999;
    if (along_axis && st.table_rate_deg_s != 0.0 && std::abs(st.temp_C - T_ref_C) < 0.5 &&
        st.temp_ramp_C_per_min == 0.0)
      candidates.push_back(s);
  }
  // IEEE 952's scale-factor test is at one mount: between mounts (IRA up,
  // then down) gravity and the Earth rate move the output by the g-terms and
  // the bias's projection, which a line through both would call
  // nonlinearity. The mount with the most rate stations is taken.
  const auto same_mount = [&](const StationMean& a, const StationMean& b) {
    return (plan.stations[a.station].C_L_RA0 - plan.stations[b.station].C_L_RA0).cwiseAbs().maxCoeff() < 1e-9;
  };
  std::vector<StationMean> rate;
  for (const StationMean& s : candidates) {
    std::vector<StationMean> group;
    for (const StationMean& t : candidates)
      if (same_mount(s, t)) group.push_back(t);
    if (group.size() > rate.size()) rate = std::move(group);
  }
  *left_out = 0;
  for (const StationMean& s : candidates)
    if (!rate.empty() && !same_mount(s, rate.front())) ++*left_out;
  return rate;
}

}  // namespace

Ieee952Figures Ieee952FromBins(const Plan& plan, const std::vector<Bin>& bins, const BinCovariance& bin_cov,
                               double T_ref_C) {
  Ieee952Figures f;
  const std::vector<StationMean> rate = Ieee952Stations(plan, bins, T_ref_C, &f.mounts_left_out);
  f.stations = static_cast<int>(rate.size());
  const int n = f.stations;
  if (n < 2) {
    f.why_not = "needs at least two rate-table stations with IRA along the table axis at T_ref";
    return f;
  }
  Eigen::VectorXd x(n), y(n);
  Eigen::MatrixXd C(n, n);
  for (int i = 0; i < n; ++i) {
    x(i) = y(i) = 0;
    for (size_t k = 0; k < rate[i].bins.size(); ++k) {
      x(i) += rate[i].weights(k) * bins[rate[i].bins[k]].omega_RA_deg_h(2);  // reference rate about IRA
      y(i) += rate[i].weights(k) * bins[rate[i].bins[k]].mean_output_deg_h;
    }
    for (int j = 0; j < n; ++j) C(i, j) = CombinedCovariance(rate[i], rate[j], bin_cov);
  }
  // Least-squares line y = a + K x over a subset: K = c . y.
  auto slope_coeffs = [&](const std::vector<int>& idx, Eigen::VectorXd* c, double* intercept) {
    c->setZero(n);
    double xm = 0, ym = 0;
    for (int i : idx) {
      xm += x(i) / idx.size();
      ym += y(i) / idx.size();
    }
    double sxx = 0;
    for (int i : idx) sxx += (x(i) - xm) * (x(i) - xm);
    if (!(sxx > 0)) return false;
    for (int i : idx) (*c)(i) = (x(i) - xm) / sxx;
    if (intercept) *intercept = ym - c->dot(y) * xm;
    return true;
  };
  std::vector<int> all, pos, neg;
  for (int i = 0; i < n; ++i) {
    all.push_back(i);
    (x(i) > 0 ? pos : neg).push_back(i);
  }
  Eigen::VectorXd c;
  double a = 0;
  if (!slope_coeffs(all, &c, &a)) {
    f.why_not = "the rate-table stations have one rate only";
    return f;
  }
  f.available = true;
  f.scale_factor = c.dot(y);
  f.scale_factor_sigma = std::sqrt(c.dot(C * c));
  f.bias_deg_h = a;
  for (int i = 0; i < n; ++i) {
    f.nonlinearity_ppm = std::max(f.nonlinearity_ppm, 1e6 * std::abs(y(i) - (a + f.scale_factor * x(i))) / std::abs(y(i)));
    f.nonlinearity_floor_ppm = std::max(f.nonlinearity_floor_ppm, 1e6 * std::sqrt(C(i, i)) / std::abs(y(i)));
  }
  Eigen::VectorXd cp, cn;
  double ap = 0, an = 0;
  if (pos.size() >= 2 && neg.size() >= 2 && slope_coeffs(pos, &cp, &ap) && slope_coeffs(neg, &cn, &an)) {
    const double kp = cp.dot(y), kn = cn.dot(y), mean = 0.5 * (kp + kn);
    f.separate_lines_available = true;
    for (int i = 0; i < n; ++i) {
      const double line = x(i) > 0 ? ap + kp * x(i) : an + kn * x(i);
      f.nonlinearity_separate_ppm = std::max(f.nonlinearity_separate_ppm, 1e6 * std::abs(y(i) - line) / std::abs(y(i)));
    }
    f.asymmetry_available = true;
    f.asymmetry_ppm = 1e6 * (kp - kn) / mean;
    const double d_kp = 1e6 * (1.0 / mean - (kp - kn) / (2 * mean * mean));
    const double d_kn = 1e6 * (-1.0 / mean - (kp - kn) / (2 * mean * mean));
    const Eigen::VectorXd g = d_kp * cp + d_kn * cn;
    f.asymmetry_sigma_ppm = std::sqrt(g.dot(C * g));
  }
  return f;
}

}  // namespace gyrocal
