// Error messages as every command prints them (docs/reliability.md, "Errors"): one line
// first, `grainflow CMD: FILE:LINE: Section/Key = value: what is wrong`, details on the
// following lines, and no value longer than a line repeated verbatim.
#pragma once

#include <string>

namespace grainflow {

/// `value` itself if it has at most `max` characters, else its head, "..." and its length.
std::string elide(const std::string& value, std::size_t max = 80);

/// The message of an error as printed: `prefix: ` and the first line of `what`, then the
/// other lines indented by two spaces; every word longer than 80 characters elided.
std::string format_error(const std::string& prefix, const std::string& what);

}  // namespace grainflow
