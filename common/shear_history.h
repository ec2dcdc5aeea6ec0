// One definition of a simple-shear history (docs/model.md, docs/layout.md): the kinds, the
// rate gamma_dot(t), the direction theta(t) of the shear velocity in the flow-vorticity
// plane, the switch time, and the scene keys that describe them. The imposed velocity is
//   u = gamma_dot(t) y (cos theta(t) e_x + sin theta(t) e_z),
// so L = gamma_dot (cos theta e_x (x) e_y + sin theta e_z (x) e_y). The point driver's
// `Loading`, the DEM's `Shear`, the flow's `Boundary` and the calibration's run protocols all
// read their protocol from here; each section only chooses which kinds it offers.
//
// Kinds (right limits at the switch time t_s; g = Shear rate):
//   startup, steady  gamma_dot = g from t = 0 (synonyms: the initial state is not part of
//                    the history), theta = 0
//   reversal         g, then -g from t_s (theta stays 0: the rate changes sign)
//   cessation        g, then 0 from t_s
//   rate_step        g, then Rate factor * g from t_s (same direction; factor >= 0)
//   rotation         g throughout; theta = 0, then Rotation angle from t_s. The rate keeps
//                    its sign, the direction turns: 180 degrees gives exactly the reversal's
//                    velocity gradient (cos and sin of multiples of 90 degrees are exact).
//   oscillatory      gamma_dot = Amplitude sin(2 pi Frequency t)
//   file             a table (History file); what the table holds depends on the consumer
//                    (t, gamma_dot for the DEM; t and the nine components of L for the point
//                    driver), so it is read by the consumer, not evaluated here.
#pragma once

#include <string>
#include <vector>

#include "common/parameters.h"

namespace grainflow {

struct ShearHistory {
  std::string kind = "startup";  // one of shear_history_kinds()
  double shear_rate = 1.0;       // g: gamma_dot before the switch [1/time]
  double switch_time = 1.0;      // t_s [time]
  double end_time = 2.0;         // [time]
  double amplitude = 1.0;        // oscillatory: gamma_dot = amplitude sin(2 pi frequency t)
  double frequency = 1.0;
  double rotation_angle = 180.0;  // rotation: theta after the switch [degrees]
  double rate_factor = 1.0;       // rate_step: gamma_dot = rate_factor g after the switch
  std::string history_file{};     // file: the table (an initializer: aggregates may leave it out)
};

/// Every kind, in the order the documentation lists them.
const std::vector<std::string>& shear_history_kinds();
bool is_shear_history_kind(const std::string& kind);
/// startup and steady are one history (constant rate from t = 0).
bool same_shear_history_kind(const std::string& a, const std::string& b);
/// True for the kinds with a switch at switch_time (reversal, cessation, rate_step, rotation).
bool has_switch(const ShearHistory& h);
/// Switch time if has_switch(h), else a negative number.
double switch_time_of(const ShearHistory& h);

/// gamma_dot just after t. Throws InputError for kind file (the consumer reads the table).
double shear_rate_at(const ShearHistory& h, double t);
/// gamma_dot just before t (the left limit at the switch).
double shear_rate_before(const ShearHistory& h, double t);
/// d gamma_dot / dt inside a smooth piece (nonzero only for oscillatory).
double shear_rate_derivative(const ShearHistory& h, double t);
/// theta just after t [rad]: 0 for every kind but rotation after its switch.
double shear_angle_at(const ShearHistory& h, double t);
double shear_angle_before(const ShearHistory& h, double t);
/// cos and sin of an angle in degrees, exact (0, +-1) at multiples of 90 degrees so that a
/// 180-degree rotation is exactly the reversal.
void direction_of(double degrees, double& c, double& s);

/// Checks a history; errors name `section`/Key (e.g. "Loading/Switch time must lie inside
/// (0, End time) for reversal").
void check_shear_history(const ShearHistory& h, const std::string& section);

/// How one scene section spells a shear history: the kinds it offers, its defaults and the
/// name and meaning of the rate key ("Wall speed" in the flow's Boundary section).
struct ShearHistoryKeys {
  std::string section;             // "Loading", "Shear", "Boundary"
  std::vector<std::string> kinds;  // subset of shear_history_kinds(), in this order
  ShearHistory defaults;
  std::string rate_key = "Shear rate";
  std::string rate_doc = "gamma_dot before the switch [1/time]";
  std::string protocol_doc;        // empty: generated from the kinds
  std::string switch_doc = "time of the switch (reversal, cessation, rate step, rotation) [time]";
  std::string file_doc;            // meaning of History file (only if the kinds hold file)
  double end_time_lower = 0;       // smallest End time the pattern accepts
};

/// The section's keys: Protocol, the rate key, Switch time, End time, then those the kinds
/// need (Amplitude and Frequency for oscillatory, Rotation angle for rotation, Rate factor
/// for rate_step, History file for file).
std::vector<ParameterSpec> shear_history_parameters(const ShearHistoryKeys& keys);
/// Parses the values of those keys (check_shear_history checks them). A key the section
/// does not declare keeps its default.
ShearHistory parse_shear_history(const ParameterValues& values, const ShearHistoryKeys& keys);
/// The values of a history as the section's keys (the inverse of parse_shear_history).
ParameterValues shear_history_values(const ShearHistory& h, const ShearHistoryKeys& keys);

}  // namespace grainflow
