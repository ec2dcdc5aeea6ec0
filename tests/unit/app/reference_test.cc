// The checked-in results against what this build computes (ASPECT's reference-output tests),
// for the cheap ones; scripts/make_references.sh regenerates them all and lists the
// expensive ones it only regenerates (docs/reference/README.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "common/parameters.h"

namespace grainflow::app {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& args, std::string* out = nullptr) {
  const std::string log = ::testing::TempDir() + "/grainflow_reference_" + std::to_string(getpid()) + ".log";
  const int rc = std::system((std::string(GRAINFLOW_BINARY) + " " + args + " > " + log + " 2>/dev/null").c_str());
  if (out) *out = read(log);
  return WEXITSTATUS(rc);
}

std::vector<std::vector<double>> read_csv(const std::string& path, std::vector<std::string>& header) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  header = split_list(line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (trim(line).empty()) continue;
    std::vector<double> r;
    for (const auto& c : split_list(line)) r.push_back(parse_real(c, path));
    rows.push_back(r);
  }
  return rows;
}

// summary.json against its reference: numbers (also inside objects and arrays) to 1e-10 of
// their size (at least 1), as the CSV columns; run times skipped; anything else exactly.
void expect_same_summary(const nlohmann::json& ref, const nlohmann::json& now, const std::string& where) {
  if (ref.is_number() && now.is_number()) {
    EXPECT_NEAR(now.get<double>(), ref.get<double>(), 1e-10 * std::max(1.0, std::abs(ref.get<double>()))) << where;
  } else if (ref.is_object() && now.is_object()) {
    for (const auto& [key, value] : ref.items()) {
      ASSERT_TRUE(now.contains(key)) << where << "/" << key;
      if (key.find("seconds") != std::string::npos) continue;  // run time, not a result
      expect_same_summary(value, now[key], where + "/" + key);
    }
  } else if (ref.is_array() && now.is_array() && ref.size() == now.size()) {
    for (std::size_t i = 0; i < ref.size(); ++i) expect_same_summary(ref[i], now[i], where + "/" + std::to_string(i));
  } else {
    EXPECT_EQ(now, ref) << where;
  }
}

// docs/reference/<command>.prm is the command's --print-parameters, byte for byte: the
// listing is deterministic, so any difference is a declaration that changed without the
// reference (rerun scripts/make_references.sh).
TEST(ReferenceOutput, ParameterListingsMatchTheCommands) {
  // scripts/make_references.sh regenerates all six.
  for (const char* cmd : {"point", "dem", "flow", "calibrate", "demo", "map"}) {
    std::string listing;
    ASSERT_EQ(run(std::string(cmd) + " --print-parameters", &listing), 0) << cmd;
    EXPECT_EQ(listing, read(std::string(GRAINFLOW_SOURCE_DIR) + "/docs/reference/" + cmd + ".prm"))
        << "docs/reference/" << cmd << ".prm is stale: run scripts/make_references.sh";
  }
}

// examples/point/result/<case>/ against a rerun. The runs are deterministic on one machine;
// between compilers and libm the exact propagator (constant coefficients) and the fixed-step
// Magnus / SDIRK2 steps change only rounding, amplified by at most the number of steps
// (~1e3): 1e-10 of the largest value of a column, against 1e-8 to 1e-2 of what a changed
// law, protocol or integrator moves (the integrator tolerances are 1e-8).
TEST(ReferenceOutput, PointExamplesMatchTheirResults) {
  // Every example has its result (a new example without one fails here: run the script).
  std::vector<std::string> examples;
  for (const auto& f : std::filesystem::directory_iterator(std::string(GRAINFLOW_SOURCE_DIR) + "/examples/point"))
    if (f.path().extension() == ".prm") examples.push_back(f.path().stem().string());
  std::sort(examples.begin(), examples.end());
  ASSERT_FALSE(examples.empty());
  for (const auto& name : examples) {
    const char* ex = name.c_str();
    SCOPED_TRACE(ex);
    const std::string ref = std::string(GRAINFLOW_SOURCE_DIR) + "/examples/point/result/" + ex;
    const std::string dir = ::testing::TempDir() + "/grainflow_reference_point_" + ex;
    ASSERT_EQ(run(std::string("point ") + GRAINFLOW_SOURCE_DIR + "/examples/point/" + ex + ".prm -o " + dir), 0);
    ASSERT_TRUE(std::filesystem::exists(ref + "/point.csv")) << "no " << ref << ": run scripts/make_references.sh";
    std::vector<std::string> h_ref, h_new;
    const auto a = read_csv(ref + "/point.csv", h_ref), b = read_csv(dir + "/point.csv", h_new);
    ASSERT_EQ(h_ref, h_new);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_FALSE(a.empty());
    for (std::size_t j = 0; j < h_ref.size(); ++j) {
      double scale = 0;
      for (const auto& r : a) scale = std::max(scale, std::abs(r[j]));
      double worst = 0;
      for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i][j] - b[i][j]));
      EXPECT_LE(worst, 1e-10 * std::max(scale, 1e-300)) << "column " << h_ref[j];
    }
    const auto ja = nlohmann::json::parse(read(ref + "/summary.json"));
    const auto jb = nlohmann::json::parse(read(dir + "/summary.json"));
    expect_same_summary(ja, jb, "");
  }
}

}  // namespace
}  // namespace grainflow::app
