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
  // Each law's keys in the subsection named after it (Material/dense, Material/structured_zr):
  // flat here, as the laws read them, with the subsection scenes declare them in. A key two
  // laws share (c1 of constant and dense) has one default, so the flat list has one meaning.
  auto add = [&](const auto& registry) {
    for (const auto& [name, entry] : registry.entries())
      for (ParameterSpec p : entry.parameters) {
        p.subsection = name;
        s.entries.push_back(p);
      }
  };
  add(CoefficientLawRegistry::instance());
  add(ModelRegistry::instance());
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
  // The shear-history keys come from their one declaration (common/shear_history.h).
  SectionSpec s{"Loading", shear_history_parameters(loading_keys())};
  s.entries.push_back({"Initial state", "rest", PatternKind::Selection, 0, 0, "rest|steady",
                       "rest: zero stress, L = 0 before t = 0; steady: steady state under L(0)"});
  return s;
}

ShearProtocol shear_protocol(const ParameterValues& v) { return parse_shear_history(v, loading_keys()); }

InitialState initial_state(const ParameterValues& v) {
  return v.text("Initial state") == "steady" ? InitialState::steady : InitialState::rest;
}

}  // namespace grainflow::constitutive
