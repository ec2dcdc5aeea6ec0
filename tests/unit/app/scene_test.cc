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

}  // namespace
}  // namespace grainflow::app
