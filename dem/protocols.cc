#include "dem/protocols.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace grainflow::dem {
namespace {

class Steady : public Protocol {
 public:
  explicit Steady(const ParameterValues& v) : g_(v.real("Shear rate")) {}
  std::string name() const override { return "steady"; }
  double shear_rate(double) const override { return g_; }

 private:
  double g_;
};

/// gamma_dot = g before the switch, `after_factor` * g from the switch time on.
class Switch : public Protocol {
 public:
  Switch(const ParameterValues& v, std::string name, double after_factor)
      : name_(std::move(name)), g_(v.real("Shear rate")), ts_(v.real("Switch time")), factor_(after_factor) {}
  std::string name() const override { return name_; }
  double shear_rate(double t) const override { return t < ts_ ? g_ : factor_ * g_; }
  double switch_time() const override { return ts_; }

 private:
  std::string name_;
  double g_, ts_, factor_;
};

class Oscillatory : public Protocol {
 public:
  explicit Oscillatory(const ParameterValues& v) : a_(v.real("Amplitude")), f_(v.real("Frequency")) {}
  std::string name() const override { return "oscillatory"; }
  double shear_rate(double t) const override { return a_ * std::sin(2 * M_PI * f_ * t); }

 private:
  double a_, f_;
};

/// Table of (t, gamma_dot), linear interpolation, constant beyond the ends. Lines starting
/// with '#' and a header line that is not numeric are skipped; separators: comma or blanks.
class FromFile : public Protocol {
 public:
  explicit FromFile(const ParameterValues& v) {
    const std::string path = v.text("History file");
    std::ifstream in(path);
    if (!in) throw InputError("Shear/History file: cannot read '" + path + "'");
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      for (char& c : line)
        if (c == ',' || c == ';' || c == '\t') c = ' ';
      const std::string s = trim(line);
      if (s.empty() || s[0] == '#') continue;
      std::istringstream ls(s);
      double t, g;
      if (!(ls >> t >> g)) {
        if (t_.empty() && lineno == 1) continue;  // header
        throw InputError("Shear/History file " + path + ": line " + std::to_string(lineno) + " is not 't gamma_dot'");
      }
      if (!t_.empty() && !(t > t_.back()))
        throw InputError("Shear/History file " + path + ": times must increase (line " + std::to_string(lineno) + ")");
      t_.push_back(t);
      g_.push_back(g);
    }
    if (t_.empty()) throw InputError("Shear/History file " + path + " holds no (t, gamma_dot) rows");
  }
  std::string name() const override { return "file"; }
  double shear_rate(double t) const override {
    if (t <= t_.front()) return g_.front();
    if (t >= t_.back()) return g_.back();
    std::size_t k = std::size_t(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin());
    const double w = (t - t_[k - 1]) / (t_[k] - t_[k - 1]);
    return (1 - w) * g_[k - 1] + w * g_[k];
  }

 private:
  std::vector<double> t_, g_;
};

}  // namespace

GRAINFLOW_REGISTER(Protocol, "steady", "constant Shear rate", {},
                   [](const ParameterValues& v) -> std::unique_ptr<Protocol> { return std::make_unique<Steady>(v); })
GRAINFLOW_REGISTER(Protocol, "reversal", "Shear rate, then -Shear rate from Switch time", {},
                   [](const ParameterValues& v) -> std::unique_ptr<Protocol> { return std::make_unique<Switch>(v, "reversal", -1.0); })
GRAINFLOW_REGISTER(Protocol, "cessation", "Shear rate, then 0 from Switch time", {},
                   [](const ParameterValues& v) -> std::unique_ptr<Protocol> { return std::make_unique<Switch>(v, "cessation", 0.0); })
GRAINFLOW_REGISTER(Protocol, "oscillatory", "Amplitude sin(2 pi Frequency t)", {},
                   [](const ParameterValues& v) -> std::unique_ptr<Protocol> { return std::make_unique<Oscillatory>(v); })
GRAINFLOW_REGISTER(Protocol, "file", "table t, gamma_dot from History file, linear interpolation", {},
                   [](const ParameterValues& v) -> std::unique_ptr<Protocol> { return std::make_unique<FromFile>(v); })

std::unique_ptr<Protocol> make_protocol(const ParameterValues& shear) {
  return ProtocolRegistry::instance().create(shear.text("Protocol"), shear);
}

}  // namespace grainflow::dem
