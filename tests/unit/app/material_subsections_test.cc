// The Material section of the scenes: each law's keys in the subsection named after it
// (app/scene_subsections.h), and the flat spelling of old scenes still accepted.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "app/scene.h"
#include "common/parameters.h"
#include "constitutive/parameters.h"

namespace grainflow::app {
namespace {

std::vector<SectionSpec> point_like() { return {constitutive::material_section()}; }

// --print-parameters lists each law's keys under the law's name.
TEST(MaterialSubsections, EachLawsKeysInItsOwnSubsection) {
  Scene s(point_like());
  const std::string ref = s.reference();
  for (const char* sub : {"subsection constant", "subsection dense", "subsection table", "subsection structured_zr"})
    EXPECT_NE(ref.find(sub), std::string::npos) << sub;
  s.load_text("subsection Material\n set Coefficient law = dense\n subsection dense\n  set c1 = -1\n  set kappa = 0.5\n "
              "end\n subsection constant\n  set c1 = 7\n end\nend\n",
              {"Material/structured_zr/fabric_rate=3"});
  const ParameterValues m = s.section("Material");
  // The selected law's keys, not those of the constant law with the same name.
  EXPECT_EQ(m.real("c1"), -1);
  EXPECT_EQ(m.real("kappa"), 0.5);
  EXPECT_EQ(m.real("fabric_rate"), 3);
  EXPECT_EQ(s.section("Material/constant").real("c1"), 7);
}

// A scene of before the subsections: the flat key sets it in every law that declares it.
TEST(MaterialSubsections, FlatKeysOfOldScenesStillSetTheLawsKeys) {
  Scene old_scene(point_like()), new_scene(point_like());
  old_scene.load_text("subsection Material\n set Coefficient law = dense\n set c4 = 0.3\n set kappa = 2\n"
                      " set fabric_rate = 4\nend\n",
                      {"Material/n2=0.5"});
  new_scene.load_text("subsection Material\n set Coefficient law = dense\n subsection dense\n  set c4 = 0.3\n"
                      "  set kappa = 2\n  set n2 = 0.5\n end\n subsection structured_zr\n  set fabric_rate = 4\n end\nend\n",
                      {});
  EXPECT_EQ(old_scene.section("Material").all(), new_scene.section("Material").all());
  EXPECT_EQ(old_scene.section("Material/constant").real("c4"), 0.3);  // as the one flat key did
  // A flat key no law declares is still an error naming it.
  try {
    Scene bad(point_like());
    bad.load_text("subsection Material\n set c5 = 1\nend\n", {});
    FAIL() << "c5 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c5"), std::string::npos) << e.what();
  }
}

// Code that builds a Material section from the flat declarations (tests, benchmarks, the
// structure fit) sets a key two laws share once: its defaults must agree.
TEST(MaterialSubsections, KeysTwoLawsShareHaveOneDefault) {
  std::map<std::string, std::string> seen;
  for (const auto& e : constitutive::material_section().entries) {
    const auto it = seen.find(e.name);
    if (it == seen.end())
      seen[e.name] = e.default_value;
    else
      EXPECT_EQ(it->second, e.default_value) << e.name << " (" << e.subsection << ")";
  }
}

}  // namespace
}  // namespace grainflow::app
