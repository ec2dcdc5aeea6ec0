// The DEM's shear protocols (dem/protocols.h): the adapter over the one definition of a
// shear history gives gamma_dot(t), theta(t) and the switch of every kind, the Shear section
// declares and parses the new keys, and bad values name the key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "common/shear_history.h"
#include "dem/protocols.h"
#include "dem/scene.h"
#include "helpers.h"

using namespace grainflow::dem;
using grainflow::InputError;

namespace {

ShearConfig shear(const std::string& kind) {
  ShearConfig s;
  s.protocol = kind;
  s.shear_rate = 0.2;
  s.switch_time = 10;
  s.end_time = 20;
  s.rate_factor = 2.5;
  s.rotation_angle = 135;
  return s;
}

TEST(DemProtocol, RatesAnglesAndSwitchOfEveryKind) {
  struct Case {
    const char* kind;
    double before, after, angle_after, switch_time;
  };
  for (const Case& c : {Case{"steady", 0.2, 0.2, 0, -1}, Case{"reversal", 0.2, -0.2, 0, 10},
                        Case{"cessation", 0.2, 0.0, 0, 10}, Case{"rate_step", 0.2, 0.5, 0, 10},
                        Case{"rotation", 0.2, 0.2, 135 * M_PI / 180, 10}}) {
    const auto p = make_protocol(shear_values(shear(c.kind)));
    EXPECT_EQ(p->name(), c.kind);
    EXPECT_EQ(p->shear_rate(9.99), c.before) << c.kind;
    EXPECT_EQ(p->shear_rate(10.0), c.after) << c.kind;
    EXPECT_EQ(p->shear_angle(9.99), 0.0) << c.kind;
    EXPECT_EQ(p->shear_angle(10.0), c.angle_after) << c.kind;
    EXPECT_EQ(p->switch_time(), c.switch_time) << c.kind;
  }
  ShearConfig o = shear("oscillatory");
  o.amplitude = 0.3;
  o.frequency = 0.25;
  EXPECT_NEAR(make_protocol(shear_values(o))->shear_rate(1.0), 0.3, 1e-15);
}

TEST(DemProtocol, FileTableIsInterpolated) {
  const std::string dir = dem_test::temp_dir("protocol_file");
  std::ofstream(dir + "/g.csv") << "t,gamma_dot\n0,0.1\n2,0.3\n";
  ShearConfig s = shear("file");
  s.history_file = dir + "/g.csv";
  const auto p = make_protocol(shear_values(s));
  EXPECT_NEAR(p->shear_rate(1.0), 0.2, 1e-15);
  EXPECT_EQ(p->shear_rate(5.0), 0.3);
  EXPECT_EQ(p->shear_angle(5.0), 0.0);
}

TEST(DemProtocol, ShearSectionDeclaresAndParsesTheNewKeys) {
  std::vector<std::string> keys;
  for (const auto& sec : declare_scene_sections())
    if (sec.path == "Shear")
      for (const auto& e : sec.entries) keys.push_back(e.name);
  for (const char* k : {"Protocol", "Shear rate", "Switch time", "End time", "Amplitude", "Frequency", "History file",
                        "Rotation angle", "Rate factor"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  auto section = [](const std::string& path) {
    grainflow::ParameterValues v(path);
    for (const auto& sec : declare_scene_sections())
      if (sec.path == path)
        for (const auto& e : sec.entries) v.set(e.name, e.default_value);
    if (path == "Shear") {
      v.set("Protocol", "rotation");
      v.set("Rotation angle", "90");
      v.set("Switch time", "5");
      v.set("End time", "8");
    }
    if (path == "Particles") v.set("Number", "108");
    return v;
  };
  const SceneConfig c = parse_scene(section);
  EXPECT_EQ(c.shear.protocol, "rotation");
  EXPECT_EQ(c.shear.rotation_angle, 90.0);
  EXPECT_EQ(shear_history(c.shear).rotation_angle, 90.0);
  const auto p = make_protocol(shear_values(c.shear));
  EXPECT_EQ(p->shear_angle(5.0), M_PI / 2);
}

TEST(DemProtocol, BadNewKeysNameTheKey) {
  auto error_of = [](const SceneConfig& s) {
    try {
      validate(s);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  SceneConfig s = dem_test::small_scene();
  s.shear = shear("rate_step");
  EXPECT_EQ(error_of(s), "");
  s.shear.rate_factor = -2;
  EXPECT_NE(error_of(s).find("Shear/Rate factor"), std::string::npos) << error_of(s);
  s.shear = shear("rotation");
  s.shear.switch_time = 30;  // after the end
  EXPECT_NE(error_of(s).find("Shear/Switch time"), std::string::npos) << error_of(s);
  s.shear = shear("rotation");
  s.shear.rotation_angle = 720;
  EXPECT_NE(error_of(s).find("Shear/Rotation angle"), std::string::npos) << error_of(s);
}

}  // namespace
