#include "constitutive/parameters.h"

#include "constitutive/coefficient_law.h"
#include "constitutive/model.h"

namespace grainflow::constitutive {

SectionSpec material_section() {
  using K = PatternKind;
  SectionSpec s{"Material", {}};
  s.entries.push_back({"Model", "zhang_rauenzahn", K::Selection, 0, 0, ModelRegistry::instance().names("|"),
                       "constitutive model"});
  s.entries.push_back({"Coefficient law", "constant", K::Selection, 0, 0,
                       CoefficientLawRegistry::instance().names("|"), "how tau_p, tau_f, c1..c4 depend on phi, gamma_eq"});
  s.entries.push_back({"Volume fraction", "0.6", K::Double, 0, 0.74048, "", "initial solid volume fraction phi [-]"});
  for (const auto& p : CoefficientLawRegistry::instance().all_parameters()) s.entries.push_back(p);
  // Models' own keys (e.g. structured_zr), skipping keys a coefficient law already declares.
  for (const auto& p : ModelRegistry::instance().all_parameters()) {
    bool seen = false;
    for (const auto& q : s.entries) seen = seen || q.name == p.name;
    if (!seen) s.entries.push_back(p);
  }
  return s;
}

SectionSpec integration_section() {
  using K = PatternKind;
  std::string methods = IntegratorRegistry::instance().names("|");
  return {"Integration",
          {{"Method", "auto", K::Selection, 0, 0, methods,
            "auto (exact where the rate is affine, else cvode) | exact | implicit | cvode"},
           {"Time step", "0.01", K::Double, 1e-300, 1e300, "", "implicit step / Magnus step where L varies [time]"},
           {"Tolerance", "1e-8", K::Double, 1e-300, 1, "", "cvode relative tolerance [-]"}}};
}

SectionSpec loading_section() {
  using K = PatternKind;
  return {"Loading",
          {{"Protocol", "startup", K::Selection, 0, 0, "startup|steady|reversal|cessation|oscillatory|file",
            "history of the velocity gradient (simple shear u_x = gamma_dot(t) y except for file)"},
           {"Shear rate", "1", K::Double, -1e300, 1e300, "", "gamma_dot before the switch [1/time]"},
           {"Switch time", "1", K::Double, 0, 1e300, "", "time of the reversal or cessation [time]"},
           {"End time", "2", K::Double, 0, 1e300, "", "end of the run [time]"},
           {"Initial state", "rest", K::Selection, 0, 0, "rest|steady",
            "rest: zero stress, L = 0 before t = 0; steady: steady state under L(0)"},
           {"Amplitude", "1", K::Double, -1e300, 1e300, "", "oscillatory: gamma_dot = Amplitude sin(2 pi Frequency t) [1/time]"},
           {"Frequency", "1", K::Double, 0, 1e300, "", "oscillatory frequency [1/time]"},
           {"History file", "", K::Text, 0, 0, "",
            "file protocol: CSV with header, columns t and L row-major (Lxx,Lxy,...,Lzz); a repeated t is a jump"}}};
}

ShearProtocol shear_protocol(const ParameterValues& v) {
  ShearProtocol p;
  p.kind = v.text("Protocol");
  p.shear_rate = v.real("Shear rate");
  p.switch_time = v.real("Switch time");
  p.end_time = v.real("End time");
  p.amplitude = v.real("Amplitude");
  p.frequency = v.real("Frequency");
  return p;
}

InitialState initial_state(const ParameterValues& v) {
  return v.text("Initial state") == "steady" ? InitialState::steady : InitialState::rest;
}

}  // namespace grainflow::constitutive
