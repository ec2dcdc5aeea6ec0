// The one definition of a shear history (common/shear_history.h): rates and directions of
// every kind on both sides of the switch, the exact directions at multiples of 90 degrees,
// the scene keys each section declares, and errors that name the section and key.
#include <gtest/gtest.h>

#include <cmath>

#include "common/shear_history.h"

namespace grainflow {
namespace {

ShearHistory history(const std::string& kind) {
  ShearHistory h{kind, 0.5, 3.0, 10.0};
  h.rate_factor = 4;
  h.rotation_angle = 90;
  return h;
}

TEST(ShearHistory, RateAndDirectionOfEveryKind) {
  const double ts = 3.0;
  struct Case {
    const char* kind;
    double before, after, angle_after;
  };
  for (const Case& c : {Case{"startup", 0.5, 0.5, 0}, Case{"steady", 0.5, 0.5, 0}, Case{"reversal", 0.5, -0.5, 0},
                        Case{"cessation", 0.5, 0.0, 0}, Case{"rate_step", 0.5, 2.0, 0},
                        Case{"rotation", 0.5, 0.5, M_PI / 2}}) {
    const ShearHistory h = history(c.kind);
    EXPECT_EQ(shear_rate_at(h, 0.0), c.before) << c.kind;
    EXPECT_EQ(shear_rate_at(h, std::nextafter(ts, 0.0)), c.before) << c.kind;
    EXPECT_EQ(shear_rate_at(h, ts), c.after) << c.kind;  // right limit at the switch
    EXPECT_EQ(shear_rate_before(h, ts), c.before) << c.kind;
    EXPECT_EQ(shear_angle_at(h, 1.0), 0.0) << c.kind;
    EXPECT_EQ(shear_angle_at(h, ts), c.angle_after) << c.kind;
    EXPECT_EQ(shear_angle_before(h, ts), 0.0) << c.kind;
    EXPECT_EQ(shear_rate_derivative(h, 5.0), 0.0) << c.kind;
    const bool switching = std::string(c.kind) != "startup" && std::string(c.kind) != "steady";
    EXPECT_EQ(has_switch(h), switching) << c.kind;
    EXPECT_EQ(switch_time_of(h), switching ? ts : -1.0) << c.kind;
  }
  ShearHistory o = history("oscillatory");
  o.amplitude = 2;
  o.frequency = 0.25;
  EXPECT_NEAR(shear_rate_at(o, 1.0), 2.0, 1e-15);  // 2 sin(pi/2)
  EXPECT_NEAR(shear_rate_derivative(o, 0.0), 2 * 2 * M_PI * 0.25, 1e-15);
  EXPECT_THROW(shear_rate_at(history("file"), 1.0), InputError);
  EXPECT_TRUE(same_shear_history_kind("steady", "startup"));
  EXPECT_FALSE(same_shear_history_kind("steady", "reversal"));
}

TEST(ShearHistory, DirectionsAtQuarterTurnsAreExact) {
  double c, s;
  for (const auto& [deg, cx, sx] : std::vector<std::tuple<double, double, double>>{
           {0, 1, 0}, {90, 0, 1}, {180, -1, 0}, {270, 0, -1}, {360, 1, 0}, {-90, 0, -1}, {-180, -1, 0}}) {
    direction_of(deg, c, s);
    EXPECT_EQ(c, cx) << deg;
    EXPECT_EQ(s, sx) << deg;
  }
  direction_of(135, c, s);
  EXPECT_NEAR(c, -std::sqrt(0.5), 2e-16);  // one ulp: cos(3 pi / 4) in floating point
  EXPECT_NEAR(s, std::sqrt(0.5), 2e-16);
}

ParameterValues defaults(const ShearHistoryKeys& k) {
  ParameterValues v(k.section);
  for (const auto& e : shear_history_parameters(k)) v.set(e.name, e.default_value);
  return v;
}

TEST(ShearHistory, OneDeclarationServesEverySection) {
  ShearHistoryKeys k;
  k.section = "Boundary";
  k.kinds = {"startup", "reversal", "cessation"};
  k.rate_key = "Wall speed";
  std::vector<std::string> names;
  for (const auto& e : shear_history_parameters(k)) names.push_back(e.name);
  // A section declares only the keys of the kinds it offers.
  EXPECT_EQ(names, (std::vector<std::string>{"Protocol", "Wall speed", "Switch time", "End time"}));
  k.kinds = shear_history_kinds();
  names.clear();
  for (const auto& e : shear_history_parameters(k)) names.push_back(e.name);
  for (const char* n : {"Amplitude", "Frequency", "Rotation angle", "Rate factor", "History file"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  // Parse and write back are inverse.
  ShearHistory h = history("rotation");
  h.rotation_angle = 135;
  const ShearHistory back = parse_shear_history(shear_history_values(h, k), k);
  EXPECT_EQ(back.kind, "rotation");
  EXPECT_EQ(back.shear_rate, h.shear_rate);
  EXPECT_EQ(back.switch_time, h.switch_time);
  EXPECT_EQ(back.end_time, h.end_time);
  EXPECT_EQ(back.rotation_angle, 135.0);
  EXPECT_EQ(back.rate_factor, h.rate_factor);
  // Defaults print as written (0.1, not 0.10000000000000001).
  k.defaults.shear_rate = 0.1;
  EXPECT_EQ(defaults(k).text("Wall speed"), "0.1");
}

TEST(ShearHistory, ErrorsNameTheSectionAndKey) {
  auto message = [](const ShearHistory& h) {
    try {
      check_shear_history(h, "Shear");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ShearHistory h = history("reversal");
  EXPECT_EQ(message(h), "");
  h.switch_time = 12;
  EXPECT_NE(message(h).find("Shear/Switch time"), std::string::npos) << message(h);
  h = history("rate_step");
  h.rate_factor = -1;
  EXPECT_NE(message(h).find("Shear/Rate factor"), std::string::npos) << message(h);
  h = history("rotation");
  h.rotation_angle = 400;
  EXPECT_NE(message(h).find("Shear/Rotation angle"), std::string::npos) << message(h);
  h = history("magic");
  EXPECT_NE(message(h).find("Shear/Protocol"), std::string::npos) << message(h);
  h = history("file");
  EXPECT_NE(message(h).find("Shear/History file"), std::string::npos) << message(h);
  ShearHistoryKeys k;
  k.section = "Boundary";
  k.kinds = {"startup", "reversal"};
  ParameterValues v = defaults(k);
  v.set("Protocol", "rotation");
  try {
    parse_shear_history(v, k);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Boundary/Protocol = 'rotation' is not one of startup|reversal"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace grainflow
