#include "report/allan_plot.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "io/number.h"
#include "calib/params.h"
#include "report/escape.h"

namespace gyrocal {

namespace {

// The plot's data in dir: points.dat (tau, adev, its bounds, then model/data
// with the bounds' counterparts) and model.dat (the model and each term over
// 201 taus).
void WriteCurves(const std::filesystem::path& dir, const std::vector<AdevPoint>& adev, double to_deg_h,
                 const NoiseFitResult& fit) {
  // A fitted sensor filter's mark holds past the fitted taus only: the
  // model is not drawn below them.
  const auto model_at = [&](double tau) {
    const bool defined = !fit.filter_T_s || tau >= fit.fitted_tau_range_s[0] * (1 - 1e-9);
    return defined ? std::sqrt(ModelAvar_deg_h2(fit, tau)) : NAN;
  };
  std::ofstream pts(dir / "points.dat");
  for (const auto& p : adev) {
    const double model = model_at(p.tau_s), a = p.adev * to_deg_h;
    const auto ratio = [&](double x) { return std::isfinite(model) ? FormatDouble(model / x) : std::string("NaN"); };
    pts << FormatDouble(p.tau_s) << ' ' << FormatDouble(a) << ' ' << FormatDouble(p.adev_lo * to_deg_h) << ' '
        << FormatDouble(p.adev_hi * to_deg_h) << ' ' << ratio(a) << ' ' << ratio(p.adev_hi * to_deg_h) << ' '
        << ratio(p.adev_lo * to_deg_h) << '\n';
  }
  std::ofstream model(dir / "model.dat");
  const double lo = adev.front().tau_s, hi = adev.back().tau_s;
  for (int i = 0; i <= 200; ++i) {
    const double tau = lo * std::pow(hi / lo, i / 200.0);
    const double total = model_at(tau);
    model << FormatDouble(tau) << ' ' << (std::isfinite(total) ? FormatDouble(total) : std::string("NaN"));
    for (int k = 0; k <= kMarkovSigma_deg_h; ++k) {
      const double a = TermAvar_deg_h2(fit, k, tau);
      model << ' ' << (a > 0 ? FormatDouble(std::sqrt(a)) : std::string("NaN"));
    }
    model << '\n';
  }
}

}  // namespace

bool PlotAllan(const std::vector<AdevPoint>& adev, double to_deg_h, const NoiseFitResult& fit,
               const std::string& title, const std::string& svg_path, std::string* why) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    *why = "gnuplot is not installed (Debian package gnuplot-nox): no plot drawn";
    return false;
  }
  namespace fs = std::filesystem;
  const char* tmp_env = std::getenv("TMPDIR");
  std::string templ_text = std::string(tmp_env && *tmp_env ? tmp_env : "/tmp") + "/gyrocal_plot_XXXXXX";
  std::vector<char> templ(templ_text.begin(), templ_text.end());
  templ.push_back('\0');
  if (!::mkdtemp(templ.data())) {
    *why = "cannot make a temporary folder for the plot";
    return false;
  }
  const fs::path dir = templ.data();
  struct RemovedAtEnd {  // also when writing the plot throws (a missing folder)
    fs::path dir;
    ~RemovedAtEnd() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } scratch{dir};
  WriteCurves(dir, adev, to_deg_h, fit);
  const std::string out_tmp = (dir / "plot.svg").string();
  const std::string points = (dir / "points.dat").string(), model = (dir / "model.dat").string();
  std::ofstream script(dir / "plot.gp");
  // Upper panel: the deviation, the model and each term (one colour each),
  // the fitted taus shaded; lower panel: model / data with the 68% bounds.
  script << "set terminal svg size 900,720 dynamic enhanced font 'sans,12' background rgb 'white'\n"
         << "set output " << GnuplotString(out_tmp) << "\n"
         << "set multiplot\nset lmargin 12\nset rmargin 24\n"
         << "set size 1,0.7\nset origin 0,0.3\n"
         << "set logscale xy\nset grid xtics ytics mxtics mytics\nset format x '10^{%L}'\nset format y '10^{%L}'\n"
         << "set xlabel 'tau [s]'\nset ylabel 'Allan deviation [deg/h]'\n"
         << "set title " << GnuplotString(title) << " noenhanced\nset key outside right\n"
         << "set object 1 rect from " << FormatDouble(fit.fitted_tau_range_s[0]) << ", graph 0 to "
         << FormatDouble(fit.fitted_tau_range_s[1]) << ", graph 1 fc rgb '#edf5ec' fs solid 1.0 noborder behind\n"
         << "plot " << GnuplotString(points) << " using 1:2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#1f3a93' title 'ADEV, 68% bounds', \\\n"
         << "  " << GnuplotString(model) << " using 1:2 with lines lw 2 lc rgb '#c0392b' title 'fitted total'";
  const char* names[] = {"Q", "N", "B", "K", "R", "Gauss-Markov"};
  const char* colours[] = {"#8e44ad", "#27ae60", "#d35400", "#2980b9", "#7f8c8d", "#16a085"};
  for (int k = 0; k <= kMarkovSigma_deg_h; ++k)
    if (!fit.terms[k].undetermined)
      script << ", \\\n  " << GnuplotString(model) << " using 1:" << (3 + k) << " with lines dt 2 lw 1.8 lc rgb '" << colours[k]
             << "' title '" << names[k] << "'";
  script << ", \\\n  NaN with boxes fc rgb '#edf5ec' fs solid 1.0 title 'fitted taus'\n"
         << "unset object 1\nunset title\nset size 1,0.3\nset origin 0,0\nunset logscale y\nset format y '%g'\n"
         << "set ylabel 'model / data'\n"
         << "plot " << GnuplotString(points) << " using 1:5:6:7 with yerrorbars pt 7 ps 0.5 lc rgb '#1f3a93' title 'model / data', \\\n"
         << "  1 with lines lc rgb '#555555' dt 3 notitle\n"
         << "unset multiplot\n";
  script.close();
  const std::string cmd = "gnuplot '" + (dir / "plot.gp").string() + "' 2>'" + (dir / "err.txt").string() + "'";
  const int rc = std::system(cmd.c_str());
  bool ok = rc == 0 && fs::exists(out_tmp);
  if (ok) {
    std::ifstream in(out_tmp, std::ios::binary);
    const std::string svg((std::istreambuf_iterator<char>(in)), {});
    WriteFileAtomic(svg_path, svg);
  } else {
    *why = "gnuplot failed; no plot drawn";
  }
  return ok;
}

}  // namespace gyrocal
