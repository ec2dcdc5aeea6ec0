// Scenes: bad input gets a clear error that names the key; overrides work; defaults are true.
#include <gtest/gtest.h>

#include "app/scene.h"
#include "constitutive/parameters.h"

namespace grainflow::app {
namespace {

std::vector<SectionSpec> sections() {
  return {constitutive::material_section(), constitutive::loading_section(), constitutive::integration_section()};
}

std::string error_of(const std::string& prm, const std::vector<std::string>& overrides = {}) {
  Scene s(sections());
  try {
    s.load_text(prm, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, DefaultsAndOverrides) {
  Scene s(sections());
  s.load_text("subsection Material\n set c2 = 3.5\nend\n", {"Material/tau_f=inf", "Loading/Protocol=reversal"});
  EXPECT_EQ(s.section("Material").real("c2"), 3.5);
  EXPECT_TRUE(std::isinf(s.section("Material").real("tau_f")));
  EXPECT_EQ(s.section("Loading").text("Protocol"), "reversal");
  EXPECT_EQ(s.section("Integration").text("Method"), "auto");
}

TEST(Scene, UnknownKeyIsNamed) {
  EXPECT_NE(error_of("subsection Material\n set c5 = 1\nend\n").find("c5"), std::string::npos);
  EXPECT_NE(error_of("", {"Material/kapa=1"}).find("kapa"), std::string::npos);
  EXPECT_NE(error_of("subsection Materials\n set c2 = 1\nend\n").find("Materials"), std::string::npos);
}

TEST(Scene, MalformedAndOutOfRangeValuesAreNamed) {
  EXPECT_NE(error_of("", {"Material/c2=1.0.0"}).find("c2"), std::string::npos);
  EXPECT_NE(error_of("", {"Material/tau_p=-1"}).find("tau_p"), std::string::npos);
  EXPECT_NE(error_of("", {"Material/Volume fraction=0.8"}).find("Volume fraction"), std::string::npos);
  EXPECT_NE(error_of("", {"Material/Coefficient law=magic"}).find("Coefficient law"), std::string::npos);
  EXPECT_NE(error_of("", {"Integration/Method=euler"}).find("Method"), std::string::npos);
  EXPECT_NE(error_of("", {"Loading/Shear rate=fast"}).find("Shear rate"), std::string::npos);
  EXPECT_NE(error_of("", {"Material/c2"}).find("Section/Key=value"), std::string::npos);
}

TEST(Scene, InfOnlyWhereAllowed) {
  EXPECT_EQ(error_of("", {"Material/tau_p=inf"}), "");
  EXPECT_NE(error_of("", {"Material/c2=inf"}).find("c2"), std::string::npos);
}

TEST(Scene, ReferenceListsEveryKeyWithDocumentation) {
  Scene s(sections());
  const std::string ref = s.reference();
  for (const char* key : {"Coefficient law", "tau_p", "kappa", "gamma_min", "Switch time", "Tolerance"})
    EXPECT_NE(ref.find(key), std::string::npos) << key;
}

// Errors name the line (common/prm_scan.h, docs/reliability.md "Errors").
TEST(SceneErrors, NameTheLineAndTheKey) {
  EXPECT_EQ(error_of("# a scene\nsubsection Material\n  set tau_p = -3\nend\n"), "scene:3: Material/tau_p = -3: must be >= 0");
  EXPECT_EQ(error_of("subsection Material\n set c2 = abc\nend\n"), "scene:2: Material/c2 = abc: not a number");
  EXPECT_EQ(error_of("subsection Material\n set Coefficient law = magic\nend\n").rfind("scene:2: Material/Coefficient law = magic: must be one of", 0), 0u);
  EXPECT_EQ(error_of("subsection Material\n set tau_pp = 1\nend\n"),
            "scene:2: Material/tau_pp is not a parameter (did you mean 'tau_p'?)");
  EXPECT_EQ(error_of("subsection Materials\n set c2 = 1\nend\n"), "scene:1: unknown subsection Materials (did you mean 'Material'?)");
  EXPECT_EQ(error_of("", {"Material/tau_p=-3"}), "-s Material/tau_p = -3: must be >= 0");
  // Above an upper bound of 1e300 (no bound in the message of a value below the lower one) the
  // message names the upper bound it broke.
  EXPECT_EQ(error_of("", {"Material/tau_p=1e308"}), "-s Material/tau_p = 1e308: must be <= 1e+300");
}

TEST(SceneErrors, KeySetTwiceIsAnError) {
  EXPECT_EQ(error_of("subsection Material\n set c2 = 1\n set c2 = 2\nend\n"),
            "scene:3: Material/c2 is set twice (first on line 2); remove one of the two");
  // The same key in two sections is two keys.
  EXPECT_EQ(error_of("subsection Material\n set c2 = 1\nend\nsubsection Loading\n set End time = 3\nend\n"), "");
}

TEST(SceneErrors, UnclosedSectionAndTruncatedFilesAreErrors) {
  EXPECT_EQ(error_of("subsection Material\n set c2 = 1\n"),
            "scene:1: subsection Material is not closed by 'end' (is the file complete?)");
  EXPECT_EQ(error_of("subsection Material\n set c2 = 1\nend\nend\n"), "scene:4: 'end' without an open subsection");
  EXPECT_EQ(error_of("subsection Material\n set c2\nend\n"), "scene:2: 'set c2': expected set Key = value");
  EXPECT_EQ(error_of("subsection Material\n se\n"), "scene:2: 'se' is not a statement (subsection NAME, set KEY = VALUE or end)");
}

TEST(SceneErrors, LongValuesAreElided) {
  const std::string m = error_of("subsection Material\n set c2 = " + std::string(100000, 'x') + "\nend\n");
  EXPECT_LT(m.size(), 200u) << m;
  EXPECT_NE(m.find("(100000 characters)"), std::string::npos) << m;
}

TEST(SceneErrors, CommentsAndContinuationLinesAsInDealII) {
  Scene s(sections());
  s.load_text("subsection Material # the law\n set c2 = \\\n   3.5 # continued\nend\n", {});
  EXPECT_EQ(s.section("Material").real("c2"), 3.5);
  EXPECT_EQ(s.locate("Material/c2"), "scene:2");
}

}  // namespace
}  // namespace grainflow::app
