// The demo's scene: the DEM sections, the calibration fit, the continuum cells, and the
// subsection Demo that says which protocols to run. The demo writes one ordinary scene file
// per step into DIR/scenes/, so every step can be rerun alone with its own command.
#pragma once

#include <string>
#include <vector>

#include "app/scene.h"
#include "common/parameters.h"

namespace grainflow::app {

/// Sections of a demo scene.
std::vector<SectionSpec> demo_sections();

/// The embedded default: the seed-003 dry case (phi = 0.6, mu = 0.3, e = 0.8), reduced to
/// run in minutes (see the Demo/Reductions text in it).
const char* embedded_dry_demo();

/// PRM text of the given sections of `scene` (values in force), for a sub-scene file.
std::string sections_prm(const Scene& scene, const std::vector<std::string>& paths);

/// One `subsection` block with the given key = value lines.
std::string prm_block(const std::string& section, const std::vector<std::pair<std::string, std::string>>& entries);
/// The same with `body` (whole lines, e.g. another prm_block: a subsection) inside the section,
/// indented by two spaces.
std::string prm_block(const std::string& section, const std::vector<std::pair<std::string, std::string>>& entries,
                      const std::string& body);

}  // namespace grainflow::app
