#include "dem/protocols.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace grainflow::dem {
namespace {

/// Every kind but file: gamma_dot(t), theta(t) and the switch from the one definition
/// (common/shear_history.h).
class History : public Protocol {
 public:
  explicit History(const ParameterValues& v) : h_(parse_shear_history(v, shear_keys())) {}
  std::string name() const override { return h_.kind; }
  double shear_rate(double t) const override { return shear_rate_at(h_, t); }
  double shear_angle(double t) const override { return shear_angle_at(h_, t); }
  double switch_time() const override { return switch_time_of(h_); }

 private:
  ShearHistory h_;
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

namespace {
std::unique_ptr<Protocol> history(const ParameterValues& v) { return std::make_unique<History>(v); }
}  // namespace

GRAINFLOW_REGISTER(Protocol, "steady", "constant Shear rate", {}, history)
GRAINFLOW_REGISTER(Protocol, "reversal", "Shear rate, then -Shear rate from Switch time", {}, history)
GRAINFLOW_REGISTER(Protocol, "cessation", "Shear rate, then 0 from Switch time", {}, history)
GRAINFLOW_REGISTER(Protocol, "rate_step", "Shear rate, then Rate factor * Shear rate from Switch time", {}, history)
GRAINFLOW_REGISTER(Protocol, "rotation",
                   "Shear rate throughout; the shear direction turns by Rotation angle in the flow-vorticity plane at "
                   "Switch time",
                   {}, history)
GRAINFLOW_REGISTER(Protocol, "oscillatory", "Amplitude sin(2 pi Frequency t)", {}, history)
GRAINFLOW_REGISTER(Protocol, "file", "table t, gamma_dot from History file, linear interpolation", {},
                   [](const ParameterValues& v) -> std::unique_ptr<Protocol> { return std::make_unique<FromFile>(v); })

const ShearHistoryKeys& shear_keys() {
  static const ShearHistoryKeys k = [] {
    ShearHistoryKeys k;
    k.section = "Shear";
    k.kinds = {"steady", "reversal", "cessation", "rate_step", "rotation", "oscillatory", "file"};
    k.defaults.kind = "steady";
    k.defaults.shear_rate = 0.1;
    k.defaults.switch_time = 100;
    k.defaults.end_time = 200;
    k.defaults.amplitude = 0.1;
    k.defaults.frequency = 0.05;
    k.rate_doc = "gamma_dot (1/time) of u = gamma_dot y (cos theta e_x + sin theta e_z), before the switch";
    k.protocol_doc =
        "gamma_dot(t): steady | reversal | cessation | rate_step (at Switch time) | rotation (the direction theta turns "
        "at Switch time) | oscillatory | file";
    k.switch_doc = "time of the reversal, cessation, rate step or rotation";
    k.file_doc = "file: table of t, gamma_dot (linear interpolation)";
    return k;
  }();
  return k;
}

std::unique_ptr<Protocol> make_protocol(const ParameterValues& shear) {
  return ProtocolRegistry::instance().create(shear.text("Protocol"), shear);
}

}  // namespace grainflow::dem
