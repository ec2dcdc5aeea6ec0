#include "constitutive/point_driver/loading_path.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/parameters.h"

namespace grainflow::constitutive {

const ShearHistoryKeys& loading_keys() {
  static const ShearHistoryKeys k = [] {
    ShearHistoryKeys k;
    k.section = "Loading";
    k.kinds = shear_history_kinds();
    k.defaults = ShearHistory{};  // startup, gamma_dot 1, switch at 1, end at 2
    k.protocol_doc =
        "history of the velocity gradient: simple shear u = gamma_dot(t) y (cos theta e_x + sin theta e_z) "
        "(docs/point.md), except for file";
    k.switch_doc = "time of the reversal, cessation, rate step or rotation [time]";
    k.file_doc = "file protocol: CSV with header, columns t and L row-major (Lxx,Lxy,...,Lzz); a repeated t is a jump";
    return k;
  }();
  return k;
}

Mat3 shear_velocity_gradient(const ShearProtocol& p, double t, bool before) {
  const double g = before ? shear_rate_before(p, t) : shear_rate_at(p, t);
  if (p.kind != "rotation") return simple_shear(g);
  const bool turned = before ? t > p.switch_time : t >= p.switch_time;
  double c = 1, s = 0;
  if (turned) direction_of(p.rotation_angle, c, s);
  Mat3 L = Mat3::Zero();
  L(0, 1) = g * c;
  L(2, 1) = g * s;
  return L;
}

namespace {

class ShearPath final : public LoadingPath {
 public:
  explicit ShearPath(const ShearProtocol& p) : p_(p) {
    if (p_.kind == "file") throw InputError("Loading/Protocol = file is read from the History file, not from the keys");
    check_shear_history(p_, "Loading");
    oscillatory_ = p_.kind == "oscillatory";
    // A switch that changes nothing (rate_step by 1, rotation by 0) is no jump.
    switches_ = has_switch(p_) && shear_velocity_gradient(p_, p_.switch_time, true) != shear_velocity_gradient(p_, p_.switch_time);
    before_ = shear_velocity_gradient(p_, 0.0);
    after_ = has_switch(p_) ? shear_velocity_gradient(p_, p_.switch_time) : before_;
  }
  Mat3 L(double t) const override {
    if (oscillatory_) return simple_shear(shear_rate_at(p_, t));
    return has_switch(p_) && t >= p_.switch_time ? after_ : before_;
  }
  Mat3 L_before(double t) const override {
    if (switches_ && t == p_.switch_time) return before_;
    return L(t);
  }
  Mat3 Ldot(double t) const override {
    if (!oscillatory_) return Mat3::Zero();
    return simple_shear(shear_rate_derivative(p_, t));
  }
  std::vector<double> jumps() const override {
    if (switches_) return {p_.switch_time};
    return {};
  }
  bool constant_on(double, double) const override { return !oscillatory_; }
  double end_time() const override { return p_.end_time; }

 private:
  ShearProtocol p_;
  bool switches_ = false, oscillatory_ = false;
  Mat3 before_, after_;
};

class TabulatedPath final : public LoadingPath {
 public:
  TabulatedPath(std::vector<double> t, std::vector<Mat3> L) : t_(std::move(t)), L_(std::move(L)) {
    if (t_.size() < 2 || t_.size() != L_.size()) throw InputError("a loading history needs at least two rows");
    if (t_.front() != 0.0) throw InputError("a loading history must start at t = 0");
    for (std::size_t i = 1; i < t_.size(); ++i) {
      if (t_[i] < t_[i - 1]) throw InputError("loading history times must not decrease (row " + std::to_string(i + 1) + ")");
      if (i + 1 < t_.size() && t_[i] == t_[i - 1] && t_[i + 1] == t_[i])
        throw InputError("loading history: more than two rows at t = " + std::to_string(t_[i]));
    }
    if (t_.back() == t_[t_.size() - 2]) throw InputError("loading history ends with a jump");
    for (std::size_t i = 1; i < t_.size(); ++i)
      if (t_[i] == t_[i - 1] && i > 1) jumps_.push_back(t_[i]);
  }
  // Segment k spans [t_k, t_{k+1}) with t_k < t_{k+1}; the right limit is used at a jump.
  std::size_t segment(double t) const {
    auto it = std::upper_bound(t_.begin(), t_.end(), t);
    std::size_t k = it == t_.begin() ? 0 : std::size_t(it - t_.begin()) - 1;
    if (k + 1 >= t_.size()) k = t_.size() - 2;
    while (k + 1 < t_.size() - 1 && t_[k + 1] == t_[k]) ++k;
    return k;
  }
  Mat3 L(double t) const override {
    const std::size_t k = segment(t);
    const double s = (t - t_[k]) / (t_[k + 1] - t_[k]);
    return (1 - s) * L_[k] + s * L_[k + 1];
  }
  Mat3 L_before(double t) const override {
    for (std::size_t i = 1; i < t_.size(); ++i)
      if (t_[i] == t_[i - 1] && t_[i] == t && i > 1) return L_[i - 1];
    if (t == 0 && t_[1] == 0) return L_[0];
    return L(t);
  }
  Mat3 Ldot(double t) const override {
    const std::size_t k = segment(t);
    return (L_[k + 1] - L_[k]) / (t_[k + 1] - t_[k]);
  }
  std::vector<double> jumps() const override { return jumps_; }
  std::vector<double> breakpoints() const override {
    std::vector<double> b(t_.begin() + 1, t_.end());
    b.erase(std::unique(b.begin(), b.end()), b.end());
    return b;
  }
  bool constant_on(double t0, double t1) const override {
    const double mid = 0.5 * (t0 + t1);
    const std::size_t k = segment(mid);
    return t_[k] <= t0 && t1 <= t_[k + 1] && L_[k] == L_[k + 1];
  }
  double end_time() const override { return t_.back(); }

 private:
  std::vector<double> t_;
  std::vector<Mat3> L_;
  std::vector<double> jumps_;
};

}  // namespace

std::unique_ptr<LoadingPath> make_shear_path(const ShearProtocol& p) { return std::make_unique<ShearPath>(p); }

std::unique_ptr<LoadingPath> make_tabulated_path(std::vector<double> t, std::vector<Mat3> L) {
  return std::make_unique<TabulatedPath>(std::move(t), std::move(L));
}

std::unique_ptr<LoadingPath> read_history_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read history file " + path);
  std::string line;
  std::vector<double> t;
  std::vector<Mat3> L;
  int row = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++row;
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    const auto cells = split_list(line, ',');
    if (!header_seen) {
      header_seen = true;
      // A header line names the columns; t then nine components of L.
      try {
        parse_real(cells[0], "");
      } catch (const InputError&) {
        if (cells.size() != 10) throw InputError(path + ": header must have 10 columns: t and L (row-major)");
        continue;
      }
    }
    if (cells.size() != 10)
      throw InputError(path + ":" + std::to_string(row) + ": expected 10 values (t and 9 components of L), got " +
                       std::to_string(cells.size()));
    t.push_back(parse_real(cells[0], path + ":" + std::to_string(row) + " t"));
    Mat3 m;
    for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = parse_real(cells[i + 1], path + ":" + std::to_string(row));
    L.push_back(m);
  }
  try {
    return make_tabulated_path(std::move(t), std::move(L));
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

}  // namespace grainflow::constitutive
