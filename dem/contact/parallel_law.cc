// `parallel` (dry) contact: Kelvin-Voigt normal element (linear spring K_n and a dashpot set
// from the restitution for each pair's reduced mass) and, with mu > 0, a Coulomb-limited
// tangential spring K_t = alpha K_n on the accumulated tangential displacement.
#include <cmath>
#include <limits>

#include "dem/contact/force_loop.h"
#include "dem/contact/theory.h"

namespace grainflow::dem::contact {
namespace {

class ParallelLaw : public ContactLaw {
 public:
  explicit ParallelLaw(const ParameterValues& v) {
    kn_ = v.real("Normal stiffness");
    e_ = v.real("Restitution");
    alpha_ = v.real("Tangential stiffness ratio");
    mu_ = v.real("Friction");
    if (!(e_ > 0)) throw InputError("Contact/Restitution must be > 0 for the parallel law");
    normal_.spring.k = kn_;
    normal_.damped = e_ < 1.0;
    normal_.dashpot.two_zeta_sqrt_k = e_ < 1.0 ? 2 * theory::parallel_damping_ratio(e_) * std::sqrt(kn_) : 0.0;
    tangential_.kt = alpha_ * kn_;
    tangential_.mu = mu_;
  }
  std::string name() const override { return "parallel"; }
  void setup(const LawSetup& s) override { normal_.cache(s.reference_reduced_mass); }
  double contact_time(double m_red) const override { return theory::parallel_contact_time(kn_, m_red, e_); }
  double tau_f() const override { return std::numeric_limits<double>::infinity(); }
  bool tangential() const override { return mu_ > 0 && alpha_ > 0; }
  std::map<std::string, double> parameters() const override {
    return {{"kn", kn_}, {"e", e_}, {"kt_ratio", alpha_}, {"kt", alpha_ * kn_}, {"mu", mu_},
            {"zeta", e_ < 1 ? theory::parallel_damping_ratio(e_) : 0.0}};
  }
  void compute(ForceContext& c) const override {
    if (tangential()) run_pair_loop(normal_, tangential_, c);
    else run_pair_loop(normal_, NoTangential{}, c);
  }

 private:
  double kn_, e_, alpha_, mu_;
  KelvinVoigt normal_;
  CoulombSpring tangential_;
};

}  // namespace

GRAINFLOW_REGISTER(ContactLaw, "parallel",
                   "dry: spring + dashpot in parallel (normal), Coulomb-limited tangential spring",
                   {}, [](const ParameterValues& v) -> std::unique_ptr<ContactLaw> { return std::make_unique<ParallelLaw>(v); })

}  // namespace grainflow::dem::contact
