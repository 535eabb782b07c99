#include "report/allan_plot.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "io/atomic_file.h"
#include "io/number.h"
#include "calib/params.h"

namespace gyrocal {

bool PlotAllan(const std::vector<AdevPoint>& adev, double to_deg_h, const NoiseFitResult& fit,
               const std::string& title, const std::string& svg_path, std::string* why) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    *why = "gnuplot is not installed (Debian package gnuplot-nox): no plot drawn";
    return false;
  }
  namespace fs = std::filesystem;
  char templ[] = "/tmp/gyrocal_plot_XXXXXX";
  if (!::mkdtemp(templ)) {
    *why = "cannot make a temporary folder for the plot";
    return false;
  }
  const fs::path dir = templ;
  {
    std::ofstream pts(dir / "points.dat");
    for (const auto& p : adev)
      pts << FormatDouble(p.tau_s) << ' ' << FormatDouble(p.adev * to_deg_h) << ' '
          << FormatDouble(p.adev_lo * to_deg_h) << ' ' << FormatDouble(p.adev_hi * to_deg_h) << '\n';
    std::ofstream model(dir / "model.dat");
    const double lo = adev.front().tau_s, hi = adev.back().tau_s;
    for (int i = 0; i <= 200; ++i) {
      const double tau = lo * std::pow(hi / lo, i / 200.0);
      model << FormatDouble(tau) << ' ' << FormatDouble(std::sqrt(ModelAvar_deg_h2(fit, tau)));
      for (int k = 0; k <= kMarkovSigma_deg_h; ++k) {
        const double a = TermAvar_deg_h2(fit, k, tau);
        model << ' ' << (a > 0 ? FormatDouble(std::sqrt(a)) : std::string("NaN"));
      }
      model << '\n';
    }
  }
  const std::string out_tmp = (dir / "plot.svg").string();
  std::ofstream script(dir / "plot.gp");
  script << "set terminal svg size 900,600 dynamic enhanced font 'sans,12' background rgb 'white'\n"
         << "set output '" << out_tmp << "'\n"
         << "set logscale xy\nset grid xtics ytics mxtics mytics\nset format x '10^{%L}'\nset format y '10^{%L}'\n"
         << "set xlabel 'tau [s]'\nset ylabel 'Allan deviation [deg/h]'\n"
         << "set title \"" << title << "\" noenhanced\nset key outside right\n"
         << "plot '" << (dir / "points.dat").string()
         << "' using 1:2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '#1f3a93' title 'ADEV, 68% bounds', \\\n"
         << "  '" << (dir / "model.dat").string() << "' using 1:2 with lines lw 2 lc rgb '#c0392b' title 'fitted total'";
  const char* names[] = {"Q", "N", "B", "K", "R", "Gauss-Markov"};
  for (int k = 0; k <= kMarkovSigma_deg_h; ++k)
    if (!fit.terms[k].undetermined)
      script << ", \\\n  '" << (dir / "model.dat").string() << "' using 1:" << (3 + k)
             << " with lines dt 2 lw 1.5 title '" << names[k] << "'";
  script << "\n";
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
  fs::remove_all(dir);
  return ok;
}

}  // namespace gyrocal
