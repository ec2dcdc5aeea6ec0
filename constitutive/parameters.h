// The parameter sections of the constitutive module, shared by every subcommand that runs
// the model (point, flow, calibrate, demo): one declaration, one meaning.
#pragma once

#include "common/parameters.h"
#include "constitutive/integrators/integrator.h"
#include "constitutive/point_driver/loading_path.h"
#include "constitutive/point_driver/point_driver.h"

namespace grainflow::constitutive {

/// subsection Material: Model, Coefficient law, Volume fraction, and every law's keys with
/// ParameterSpec::subsection = the law's name (scenes read them from Material/<law>).
SectionSpec material_section();
/// subsection Integration: Method, Time step, Tolerance.
SectionSpec integration_section();
/// subsection Loading: Protocol, Shear rate, Switch time, End time, Initial state, Amplitude,
/// Frequency, History file.
SectionSpec loading_section();

ShearProtocol shear_protocol(const ParameterValues& loading);
InitialState initial_state(const ParameterValues& loading);

}  // namespace grainflow::constitutive
