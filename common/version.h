// Version of the grainflow executable: the project version and the git revision it was
// built from (written at build time by cmake/write_version.cmake; "unknown" outside git).
#pragma once

namespace grainflow {

const char* version();
const char* git_revision();

}  // namespace grainflow
