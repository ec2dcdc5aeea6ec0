// calibration/ writes the data of the `table` coefficient law; the schema (structs, reader,
// writer) lives with the law in constitutive/coefficient_laws/table_file.h. These are its
// names as the fits use them.
#pragma once

#include "constitutive/coefficient_laws/table_file.h"

namespace grainflow::calibration {

using constitutive::CalibrationPoint;
using constitutive::Estimate;
using constitutive::ParametersFile;
using constitutive::PowerLaw;
using constitutive::read_parameters_file;
using constitutive::write_parameters_file;

}  // namespace grainflow::calibration
