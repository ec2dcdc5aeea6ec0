// Numbers in JSON outputs. JSON has no infinity and no NaN (a reader in another language
// rejects "inf" strings or bare NaN), so every output writes them in one standard form
// (docs/reliability.md, "Non-finite numbers"):
//   finite value        the number
//   undefined (NaN)     null                       e.g. K* of a run at rest
//   +-infinity          null, and beside it "<key>_nonfinite": "+inf" | "-inf"
//                       e.g. tau_f of a law without relaxation
// put_number writes the pair, read_json_number reads it back (and the older "inf" strings).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace grainflow {

/// The value as a JSON number, or null if it is not finite (inside arrays and maps whose keys
/// are data, where no note can be put beside it; docs/reliability.md).
nlohmann::json json_number(double v);

/// obj[key] = v in the standard form: null plus obj[key + "_nonfinite"] for +-inf.
void put_number(nlohmann::json& obj, const std::string& key, double v);

/// Reads obj[key] written by put_number: the number, +-inf where "<key>_nonfinite" says so,
/// NaN for null or a missing key. The strings "inf", "-inf", "nan" of older files are accepted.
double read_json_number(const nlohmann::json& obj, const std::string& key);

/// True if no number anywhere in `j` is NaN or infinite (what every output must satisfy).
bool json_all_finite(const nlohmann::json& j);

}  // namespace grainflow
