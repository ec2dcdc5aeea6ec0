// The keys of an implementation chosen by name live in a subsection named after it, as in
// ASPECT: `set Coefficient law = dense` in subsection Material reads its keys from subsection
// Material/dense, `set Model = structured_zr` from Material/structured_zr. Libraries declare
// such keys flat in their section with ParameterSpec::subsection set (so code that builds a
// section's values from the declarations keeps one flat list); the scene splits them into
// their subsections, and hands back the section's values with the keys of the selected
// subsections merged in, as the implementations read them.
//
// The flat spelling of a moved key (`set c4` in Material, as scenes wrote it before the
// split) is deprecated: it still sets the key in every subsection that declares it.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "common/parameters.h"

namespace grainflow::app {

/// Every spec with its ParameterSpec::subsection keys moved into sections of their own
/// ("Material" and "Material/dense", "Material/structured_zr", ...).
std::vector<SectionSpec> split_subsections(const std::vector<SectionSpec>& specs);

/// Merges into values[S] the keys of S's subsections named after a choice of a Selection key
/// of S: first of the selected ones (named after the key's value), then, for keys still
/// missing, of the others. `specs` are split specs.
void merge_selected_subsections(const std::vector<SectionSpec>& specs, std::map<std::string, ParameterValues>& values);

/// For a key not declared in `section`: its subsections named after a choice that declare it
/// (the new homes of a moved key), empty if none. `specs` are split specs.
std::vector<std::string> moved_key_homes(const std::vector<SectionSpec>& specs, const std::string& section,
                                         const std::string& key);

/// The keys of the subsections of `section` named after a choice (candidates for "did you
/// mean" of a misspelt flat key).
std::vector<std::string> moved_keys(const std::vector<SectionSpec>& specs, const std::string& section);

}  // namespace grainflow::app
