// `serial` (lubricated, resin-coated grains) contact: spring K and dashpot R in series
// (Maxwell element), no tangential force, tau_f = R/K chosen so that a head-on collision of
// two reference spheres has the restitution e (contact/theory.h derives when the contact
// ends and reproduces seed 000). One tau_f for every pair: R/K is a property of the coating.
#include <cmath>

#include "dem/contact/force_loop.h"
#include "dem/contact/theory.h"

namespace grainflow::dem::contact {
namespace {

class SerialLaw : public ContactLaw {
 public:
  explicit SerialLaw(const ParameterValues& v) {
    k_ = v.real("Normal stiffness");
    e_ = v.real("Restitution");
  }
  std::string name() const override { return "serial"; }
  void setup(const LawSetup& s) override {
    tau_ = theory::serial_tau_from_restitution(k_, s.reference_reduced_mass, e_);
    normal_.set(k_, tau_, s.time_step > 0 ? s.time_step : 1e-6);
  }
  double contact_time(double m_red) const override { return theory::serial_collision(k_, m_red, tau_).contact_time; }
  double tau_f() const override { return tau_; }
  bool tangential() const override { return false; }
  std::map<std::string, double> parameters() const override {
    return {{"K", k_}, {"kn", k_}, {"e", e_}, {"tau_f", tau_}, {"R", k_ * tau_}};
  }
  void compute(ForceContext& c) const override { run_pair_loop(normal_, NoTangential{}, c); }

 private:
  double k_, e_, tau_ = 0;
  MaxwellElement normal_;
};

}  // namespace

GRAINFLOW_REGISTER(ContactLaw, "serial", "lubricated: spring and dashpot in series (Maxwell), no tangential force",
                   {}, [](const ParameterValues& v) -> std::unique_ptr<ContactLaw> { return std::make_unique<SerialLaw>(v); })
}  // namespace grainflow::dem::contact
