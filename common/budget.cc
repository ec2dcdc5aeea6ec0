#include "common/budget.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace grainflow {

SectionSpec budget_section() {
  using K = PatternKind;
  return {"Budget",
          {{"Max steps", "1e9", K::Double, 1, 1e300, "", "largest number of time steps a run may take without --yes"},
           {"Max memory", "4", K::Double, 1e-6, 1e300, "", "largest memory a run may hold [GB] without --yes"},
           {"Max output files", "10000", K::Double, 1, 1e300, "", "largest number of files a run may write without --yes"},
           {"Max time", "7200", K::Double, 1e-9, 1e300, "",
            "longest estimated wall time [s] (at this build's measured speed) without --yes"}}};
}

BudgetLimits budget_limits(const ParameterValues& b) {
  BudgetLimits l;
  l.steps = b.real("Max steps");
  l.memory_bytes = 1e9 * b.real("Max memory");
  l.output_files = b.real("Max output files");
  l.seconds = b.real("Max time");
  return l;
}

namespace {

std::string number(double v) {
  std::ostringstream s;
  if (!std::isfinite(v)) return "unbounded";
  s << std::setprecision(3) << v;
  return s.str();
}

std::string bytes(double b) {
  if (!std::isfinite(b)) return "unbounded";
  const char* unit[] = {"B", "kB", "MB", "GB", "TB", "PB"};
  int u = 0;
  while (b >= 1000 && u < 5) b /= 1000, ++u;
  std::ostringstream s;
  s << std::setprecision(3) << b << " " << unit[u];
  return s.str();
}

std::string duration(double t) {
  if (!std::isfinite(t)) return "unbounded";
  std::ostringstream s;
  s << std::setprecision(2);
  if (t < 120)
    s << t << " s";
  else if (t < 7200)
    s << t / 60 << " min";
  else if (t < 2 * 86400)
    s << t / 3600 << " h";
  else
    s << t / 86400 << " days";
  return s.str();
}

}  // namespace

std::string describe(const RunEstimate& e) {
  std::string s = number(e.steps) + " steps, " + bytes(e.memory_bytes) + " of memory, " + number(e.output_files) +
                  " output files, about " + duration(e.seconds);
  if (!e.basis.empty()) s += " (" + e.basis + ")";
  return s;
}

std::string exceeded(const RunEstimate& e, const BudgetLimits& l) {
  std::string out;
  auto over = [&](bool cond, const std::string& clause) {
    if (cond) out += (out.empty() ? "" : "; ") + clause;
  };
  // NaN estimates (an input that makes the count meaningless) count as over.
  over(!(e.steps <= l.steps), number(e.steps) + " steps > Budget/Max steps = " + number(l.steps));
  over(!(e.memory_bytes <= l.memory_bytes),
       bytes(e.memory_bytes) + " of memory > Budget/Max memory = " + number(l.memory_bytes / 1e9) + " GB");
  over(!(e.output_files <= l.output_files),
       number(e.output_files) + " output files > Budget/Max output files = " + number(l.output_files));
  over(!(e.seconds <= l.seconds), duration(e.seconds) + " > Budget/Max time = " + number(l.seconds) + " s");
  return out;
}

bool check_budget(const RunEstimate& e, const BudgetLimits& limits, bool yes, bool dry_run, std::ostream& out) {
  const std::string over = exceeded(e, limits);
  if (dry_run) {
    out << "estimate: " << describe(e) << "\n";
    out << (over.empty() ? "within the budget\n" : "over the budget: " + over + "\n");
    return false;
  }
  if (over.empty() || yes) return true;
  throw InputError("the run would exceed its budget: " + over + "\nestimate: " + describe(e) +
                   "\nraise the limit in subsection Budget (e.g. -s 'Budget/Max time=...') or pass --yes to run it anyway");
}

}  // namespace grainflow
