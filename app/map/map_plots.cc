#include "app/map/map_plots.h"

#include <cmath>
#include <map>
#include <sstream>

#include "common/io.h"
#include "common/plot.h"

namespace grainflow::map {

namespace {

struct Quantity {
  std::string name, label, mark;  // mark: a gnuplot command with the seed's statement
  Measured MapPoint::*value;
};

std::string cell(double v) {
  std::ostringstream o;
  o.precision(6);
  if (std::isfinite(v)) o << v;
  else o << "NaN";
  return o.str();
}

}  // namespace

std::string write_map_plots(const std::vector<MapPoint>& points, const std::string& dir) {
  const std::vector<Quantity> q = {
      {"Z", "coordination number Z",
       "set label 1 'seed 004: one Z contour nearly vertical for K* >= 1e4 (critical C)' at graph 0.02, graph 1.04\n",
       &MapPoint::Z},
      {"mu_e", "effective friction mu_e = tau / p", "", &MapPoint::mu_e},
      {"tau_star", "log10 tau* = tau / (rho D^2 gamma_dot^2)", "", &MapPoint::tau_star},
      {"rate_index", "rate index c = 1 - d ln tau* / d ln K* (0 solid-like, 1 gas-like)",
       "set label 1 'seed 004: lambda-shaped contours from c = 1 (dilute, low K*) to c = 0 (dense, high K*)' at graph "
       "0.02, graph 1.04\n",
       &MapPoint::rate_index},
      {"m_prime", "net contact-time number m'' = t_contact / t_binary - 1",
       "set arrow 1 from 0.586, graph 0 to 0.586, graph 1 nohead dt 2 lc rgb 'black'\n"
       "set label 1 'seed 004: m'' curves of high K* cross at C = 0.586, m'' ~ 10' at graph 0.02, graph 1.04\n",
       &MapPoint::m_prime},
      {"group_max", "largest contact group / N", "", &MapPoint::group_max}};
  // Grid file: one block per C (blank line between), columns C, log10 K*, then each quantity.
  std::map<double, std::map<double, const MapPoint*>> grid;
  for (const auto& p : points) grid[p.C][p.K_star] = &p;
  std::ostringstream g;
  g << "# C,log10_K_star";
  for (const auto& x : q) g << "," << x.name;
  g << "\n";
  for (const auto& [c, row] : grid) {
    for (const auto& [k, p] : row) {
      g << cell(c) << "," << cell(std::log10(k));
      for (const auto& x : q) {
        const double v = (p->*(x.value)).value;
        g << "," << cell(x.name == "tau_star" ? std::log10(v) : v);
      }
      g << "\n";
    }
    g << "\n";
  }
  make_directories(dir);
  write_file_atomic(dir + "/map_grid.dat", g.str());

  PlotSet plots(dir, "plots/");
  for (std::size_t i = 0; i < q.size(); ++i) {
    std::ostringstream s;
    s << "set title '" << q[i].label << "' offset 0,1\nset xlabel 'solid fraction C'\nset ylabel 'log10 K*'\n"
      << "set view map\nset pm3d map interpolate 4,4\nset contour base\nset cntrparam levels auto 8\n"
      << "set cntrlabel onecolor format '%.3g' start 5 interval 40\nset key off\nset palette rgb 33,13,10\n"
      << q[i].mark << "splot 'map_grid.dat' using 1:2:" << i + 3 << " with pm3d notitle, '' using 1:2:" << i + 3
      << " with lines nosurface lc rgb 'black' notitle, '' using 1:2:" << i + 3
      << " with labels boxed notitle nosurface, '' using 1:2:(0) with points pt 7 ps 0.6 lc rgb 'white' nocontours "
         "notitle\n";
    plots.plot("map_" + q[i].name, s.str());
  }
  // Against C, one curve per K* (the seed's Fig. 5b/6 for m'; tau_p gamma_dot of dense slow flow).
  std::ostringstream byk;
  std::map<double, std::map<double, const MapPoint*>> rows;
  for (const auto& p : points) rows[p.K_star][p.C] = &p;
  for (const auto& [k, row] : rows) {
    byk << "# K* " << cell(k) << "\n";
    for (const auto& [c, p] : row)
      byk << cell(c) << "," << cell(p->m_prime.value) << "," << cell(p->m_prime.se) << "," << cell(p->tau_p_gamma_dot.value)
          << "," << cell(p->tau_p_gamma_dot.se) << "\n";
    byk << "\n\n";
  }
  write_file_atomic(dir + "/map_by_stiffness.dat", byk.str());
  std::ostringstream titles;
  int n = 0;
  for (const auto& [k, row] : rows) titles << (n++ ? "," : "") << "'K* = " << cell(k) << "'";
  auto against_c = [&](const std::string& name, const std::string& ylabel, int col, const std::string& extra) {
    std::ostringstream s;
    s << "set xlabel 'solid fraction C'\nset ylabel '" << ylabel << "'\nset logscale y\nset key left top\n"
      << "array T[" << rows.size() << "] = [" << titles.str() << "]\n" << extra
      << "plot for [i=0:" << rows.size() - 1 << "] 'map_by_stiffness.dat' index i using 1:" << col << ":" << col + 1
      << " with yerrorlines title T[i+1]\n";
    plots.plot(name, s.str());
  };
  against_c("m_prime_against_C", "m''", 2,
            "set arrow 1 from 0.586, graph 0 to 0.586, graph 1 nohead dt 2\nset label 1 'seed 004: C = 0.586, m'' ~ 10' "
            "at 0.586, 10 point pt 6 ps 3 offset 1.5, -1.5\n");
  against_c("tau_p_gamma_dot_against_C", "tau_p gamma_dot (live contact ages)", 4, "");
  return plots.markdown();
}

}  // namespace grainflow::map
