#include "app/demo_scene.h"

#include <sstream>

#include "app/calibrate/pipeline.h"
#include "app/calibrate/structure_study.h"
#include "dem/api.h"

namespace grainflow::app {

std::vector<SectionSpec> demo_sections() {
  using K = PatternKind;
  std::vector<SectionSpec> s = dem::declare_scene_sections();
  s.push_back(calibration::fit_section());
  s.push_back(calibration::structure_section());
  s.push_back({"Demo",
               {{"Title", "dry frictional spheres (seed-003 case)", K::Text, 0, 0, "", "name of the case in the report"},
                {"Reductions", "", K::Text, 0, 0, "", "what the demo reduces against the paper (quoted in the report)"},
                {"Shear rates", "0.1", K::DoubleList, 1e-300, 1e300, "",
                 "DEM shear rates [1/time]; the first one is the reversal/cessation comparison"},
                {"Switch time", "100", K::Double, 1e-300, 1e300, "", "DEM time of the reversal and the cessation [time]"},
                {"End time", "150", K::Double, 1e-300, 1e300, "", "end of every DEM run [time]"},
                {"Seeds", "1", K::Integer, 1, 100, "", "independent DEM replicas"},
                {"Jobs", "2", K::Integer, 1, 64, "", "DEM runs at the same time"}}});
  s.push_back({"Continuum",
               {{"Density", "1.146", K::Double, 0, 1e300, "",
                 "rho of the continuum [mass/length^3] (phi m / (4/3 pi a^3) for the DEM grains)"},
                {"Gap", "20", K::Double, 1e-300, 1e300, "", "planar Couette gap H [length]; wall speed = gamma_dot H"},
                {"Inner radius", "20", K::Double, 1e-300, 1e300, "", "cylindrical Couette inner radius [length]"},
                {"Outer radius", "30", K::Double, 1e-300, 1e300, "", "cylindrical Couette outer radius [length]"},
                {"Cells", "40", K::Integer, 1, 100000, "", "cells across the gap"},
                {"Time step", "0.05", K::Double, 1e-300, 1e300, "", "continuum time step [time]"},
                {"Output interval", "0.25", K::Double, 1e-300, 1e300, "", "continuum sampling interval [time]"}}});
  return s;
}

const char* embedded_dry_demo() {
  return R"(# Embedded default of `grainflow demo`: the seed-003 dry case.
subsection Demo
  set Title = dry frictional spheres, seed-003 case (phi = 0.6, mu = 0.3, e = 0.8)
  set Reductions = N = 864 as in the paper; steady shear for a strain of 4 (paper: 10) and 2 after the switch (paper: 10), one seed
  set Shear rates = 0.1
  set Switch time = 40
  set End time = 60
  set Seeds = 1
  set Jobs = 2
end
subsection Particles
  set Number = 864
  set Radius = 1
  set Mass = 1
  set Polydispersity = 0
  set Volume fraction = 0.6
end
subsection Contact
  set Law = parallel
  set Normal stiffness = 40000
  set Restitution = 0.8
  set Friction = 0.3
end
subsection Preparation
  # start-up from rest of an unjammed packing (frictionless compression, then friction on)
  set Protocol = unjammed
end
subsection Run
  set Time step = auto
  set Seed = 1
  set Sample interval = 0.2
  set Statistics = stress, pressure, fabric, ages
  # Jobs = 2 runs fill the two cores, one thread each; N = 864 fits in cache, so re-sorting
  # buys nothing here and the runs keep the trajectory of the verified first version
  set Threads = 1
  set Sort = false
end
subsection Fit
  set Mode = both
  set Stress = contact
  # rest of the table law: tau_p = kappa / 1e-4 after a cessation (dense, slow flow)
  set Rest shear rate = 1e-4
end
subsection Structure
  # the structured_zr law beside the ZR law, fitted with Z and the fabric (docs/structure.md).
  # No fit behind these numbers saw a reversal: the keys the demo's two runs cannot determine
  # are fixed at the values of the structure study at phi = 0.58, 0.60 and 0.62 (192, 64 and
  # 24 seeds; one parameter set for the three states) that saw start-ups (unjammed, after
  # their gap closing; jammed), cessations and turns of the shear direction by 45, 60 and 90
  # degrees, every reversal and 135-degree turn held out (examples/structure/README.md,
  # "The fitted protocols on 192 and 64 seeds too": of its fits the one with the lowest
  # objective, from start values x 1.5): the fabric rate and renewal, the network break,
  # its exponent and its dependence on phi, the load-bearing fabric rate, the alignment
  # gating of creation, production and the viscous part, the viscous network exponent and the
  # rigidity threshold. The fabric amplitude, the creation and Z_ss are fitted here on the
  # demo's start-up and cessation, from a strain of 0.03 on (the gaps of the unjammed packing
  # close before). The demo's reversal is in no fit.
  set Fit = true
  set Free parameters = fabric_amplitude, network_build, Z_ss
  set Gap closing strain = 0.03
  set fabric_rate = 16.60
  set network_build = 5.597
  set network_break = 1.426
  set network_break_exponent = 1
  set network_break_phi_slope = 62.63
  set network_fabric_rate = 12.54
  set network_creation_alignment = 0
  set network_viscous = 8
  set network_alignment = 5.443
  set network_load_alignment = 0.7081
  set network_rigidity = 0.8093
  # 5 % of the viscous part stays when the network is gone (a priori): keeps the Couette
  # flows well posed after the reversal
  set network_viscous_floor = 0.05
  set fabric_renewal = 1.15
end
)";
}

std::string prm_block(const std::string& section, const std::vector<std::pair<std::string, std::string>>& entries) {
  return prm_block(section, entries, "");
}

std::string prm_block(const std::string& section, const std::vector<std::pair<std::string, std::string>>& entries,
                      const std::string& body) {
  std::ostringstream out;
  out << "subsection " << section << "\n";
  for (const auto& [k, v] : entries) out << "  set " << k << " = " << v << "\n";
  std::istringstream lines(body);
  for (std::string line; std::getline(lines, line);) out << "  " << line << "\n";
  out << "end\n";
  return out.str();
}

std::string sections_prm(const Scene& scene, const std::vector<std::string>& paths) {
  std::string out;
  for (const auto& p : paths) {
    const ParameterValues v = scene.section(p);
    std::vector<std::pair<std::string, std::string>> entries(v.all().begin(), v.all().end());
    out += prm_block(p, entries);
  }
  return out;
}

}  // namespace grainflow::app
