// Bad scenes are rejected with a message naming the key; the neighbour list and the contact
// store do what the engine relies on.
#include <gtest/gtest.h>

#include <set>

#include "common/parameters.h"
#include "dem/contact_store.h"
#include "dem/initial_state.h"
#include "dem/neighbour.h"
#include "dem/scene.h"
#include "helpers.h"

using namespace grainflow::dem;
using grainflow::InputError;

namespace {
std::string error_of(const SceneConfig& s) {
  try {
    validate(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(DemScene, DefaultsAreValidAndAutoStepIsFiftiethOfContactTime) {
  SceneConfig s;
  EXPECT_EQ(error_of(s), "");
  EXPECT_NEAR(time_step(s), 0.0111352 / 50, 1e-8);
  s.contact.law = "serial";
  EXPECT_NEAR(time_step(s), 0.012068 / 50, 2e-7);
}

TEST(DemScene, RejectsVolumeFractionAbovePacking) {
  SceneConfig s;
  s.particles.volume_fraction = 0.76;
  const auto m = error_of(s);
  EXPECT_NE(m.find("Particles/Volume fraction"), std::string::npos) << m;
  EXPECT_NE(m.find("cannot be packed"), std::string::npos) << m;
}

TEST(DemScene, RejectsOverlappingPolydisperseSpread) {
  SceneConfig s;
  s.particles.polydispersity = 0.2;
  s.particles.volume_fraction = 0.68;  // FCC holds +-20 % only up to ~0.45; 0.68 > random close packing
  const auto m = error_of(s);
  EXPECT_NE(m.find("Particles/Polydispersity"), std::string::npos) << m;
  EXPECT_NE(m.find("overlap"), std::string::npos) << m;
  s.particles.volume_fraction = 0.6;  // compressible from a looser lattice
  EXPECT_EQ(error_of(s), "");
}

TEST(DemScene, RejectsTimeStepThatCannotResolveContact) {
  SceneConfig s;
  s.run.time_step = 0.002;  // t_c = 0.0111: only 5.5 steps per contact
  const auto m = error_of(s);
  EXPECT_NE(m.find("Run/Time step"), std::string::npos) << m;
  EXPECT_NE(m.find("t_c"), std::string::npos) << m;
  s.run.time_step = 0.001;
  EXPECT_EQ(error_of(s), "");
}

TEST(DemScene, RejectsUnknownStatisticAndUnknownLaw) {
  SceneConfig s;
  s.run.statistics = {"stress", "temperature"};
  auto m = error_of(s);
  EXPECT_NE(m.find("Run/Statistics"), std::string::npos) << m;
  EXPECT_NE(m.find("temperature"), std::string::npos) << m;
  s.run.statistics = {"stress"};
  s.contact.law = "hertz";
  m = error_of(s);
  EXPECT_NE(m.find("Contact/Law"), std::string::npos) << m;
}

TEST(DemScene, SectionsDeclareTheIssueKeys) {
  std::set<std::string> keys;
  for (const auto& sec : declare_scene_sections())
    for (const auto& e : sec.entries) keys.insert(sec.path + "/" + e.name);
  for (const char* k : {"Particles/Number", "Particles/Radius", "Particles/Mass", "Particles/Polydispersity",
                        "Particles/Volume fraction", "Contact/Law", "Contact/Normal stiffness", "Contact/Restitution",
                        "Contact/Tangential stiffness ratio", "Contact/Friction", "Shear/Protocol", "Shear/Shear rate",
                        "Shear/Switch time", "Shear/End time", "Shear/Amplitude", "Shear/Frequency", "Shear/History file",
                        "Run/Time step", "Run/Seed", "Run/Sample interval", "Run/Statistics", "Run/Checkpoint interval"})
    EXPECT_TRUE(keys.count(k)) << k;
}

// The cell-list build finds exactly the pairs a brute-force minimum-image search finds,
// with a Lees-Edwards offset that is not a multiple of the cell width.
TEST(DemNeighbour, VerletListMatchesBruteForceWithLeesEdwardsOffset) {
  SceneConfig s = dem_test::small_scene(500, 0.3, 1.0, 1.0);
  Particles p;
  LeesEdwardsBox box;
  make_initial_state(s, 1.0, p, box);
  Random rng(7);
  for (auto& x : p.x) x = Vec3(rng.uniform() * box.L.x(), rng.uniform() * box.L.y(), rng.uniform() * box.L.z());
  for (double offset : {0.0, 0.37 * box.L.x(), 0.93 * box.L.x()}) {
    box.offset = offset;
    NeighbourList nl;
    const double r = 2.6;
    nl.build(p, box, r);
    std::set<std::pair<unsigned, unsigned>> brute, listed;
    for (unsigned i = 0; i < p.size(); ++i)
      for (unsigned j = i + 1; j < p.size(); ++j) {
        Vec3 d = p.x[i] - p.x[j];
        box.minimum_image(d);
        if (d.norm() < r) brute.insert({i, j});
      }
    for (std::size_t k = 0; k < nl.size(); ++k) listed.insert({nl.first[k], nl.second[k]});
    EXPECT_GT(brute.size(), 500u);
    EXPECT_EQ(listed, brute) << "offset " << offset;
    EXPECT_EQ(listed.size(), nl.size());  // no duplicates
    for (std::size_t k = 1; k < nl.size(); ++k)  // sorted by first, then second
      EXPECT_TRUE(nl.first[k - 1] < nl.first[k] || (nl.first[k - 1] == nl.first[k] && nl.second[k - 1] < nl.second[k]));
    // The threaded build lists the same pairs in the same order.
    NeighbourList nl3;
    nl3.build(p, box, r, 3);
    EXPECT_EQ(nl3.first, nl.first);
    EXPECT_EQ(nl3.second, nl.second);
  }
}

// Histories move with their pair when the list is rebuilt, also when the particles were
// re-sorted (a pair whose order flipped gets the opposite tangential displacement, which is
// that of the first particle relative to the second); non-contacts start empty.
TEST(DemContactStore, HistorySurvivesRebuild) {
  const std::vector<std::uint32_t> old_first = {0, 1, 2}, old_second = {5, 3, 4};
  const std::vector<std::uint32_t> new_first = {0, 0, 1, 2, 3}, new_second = {2, 5, 2, 4, 5};
  auto filled = [] {
    ContactStore st;
    st.resize(3);
    st.active = {1, 0, 1};
    st.history[0].xi[1] = 0.25;
    st.history[0].t_created = 3.5;
    st.history[2].normal_force = 7.0;
    return st;
  };
  ContactStore st = filled();
  st.remap(old_first, old_second, new_first, new_second, {}, 6);
  ASSERT_EQ(st.active.size(), 5u);
  EXPECT_EQ(st.active, (std::vector<std::uint8_t>{0, 1, 0, 1, 0}));
  EXPECT_EQ(st.history[1].xi[1], 0.25);
  EXPECT_EQ(st.history[1].t_created, 3.5);
  EXPECT_EQ(st.history[3].normal_force, 7.0);
  EXPECT_EQ(st.live(), 2u);
  // Slots 0 and 5 swapped: the pair (0, 5) becomes (5, 0) = (0, 5) with i and j exchanged.
  ContactStore moved = filled();
  moved.remap(old_first, old_second, new_first, new_second, {5, 1, 2, 3, 4, 0}, 6);
  EXPECT_EQ(moved.active, (std::vector<std::uint8_t>{0, 1, 0, 1, 0}));
  EXPECT_EQ(moved.history[1].xi[1], -0.25);
  EXPECT_EQ(moved.history[1].t_created, 3.5);
  EXPECT_EQ(moved.history[3].normal_force, 7.0);
  // A live contact that the new list lacks is a logic error, not a silent loss.
  ContactStore lost = filled();
  EXPECT_THROW(lost.remap(old_first, old_second, {0}, {2}, {}, 6), std::logic_error);
}
