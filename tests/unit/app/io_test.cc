// common/io.h and common/output_set.h: a failed write (disk full, read-only) leaves the
// previous complete file or none and names the final file and the reason; the CSV writer
// refuses non-finite values it was not told about; a rerun replaces a folder's files as a set.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_helpers.h"
#include "common/io.h"
#include "common/output_set.h"

namespace grainflow {
namespace {

namespace fs = std::filesystem;
using test::count_temporaries;
using test::read_file;
using test::TinyFilesystem;

std::string fresh_dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/io_" + name + "_" + std::to_string(getpid());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const OutputError& e) {
    return e.what();
  }
  return "";
}

TEST(AtomicWrite, CompleteFileAndNoTemporary) {
  const std::string d = fresh_dir("atomic");
  write_file_atomic(d + "/a.txt", "hello\n");
  EXPECT_EQ(read_file(d + "/a.txt"), "hello\n");
  {
    AtomicFile f(d + "/a.txt");
    f.write("half");
  }  // not committed: the old file stays
  EXPECT_EQ(read_file(d + "/a.txt"), "hello\n");
  EXPECT_EQ(count_temporaries(d), 0);
}

TEST(AtomicWrite, DiskFullKeepsThePreviousFileAndNamesTheReason) {
  TinyFilesystem tiny("io_full", "64k");
  if (!tiny.mounted()) GTEST_SKIP() << "cannot mount a 64 KiB tmpfs here (needs root and mount permission)";
  const std::string path = tiny.dir() + "/big.txt";
  write_file_atomic(path, "previous run\n");
  const std::string m = message_of([&] { write_file_atomic(path, std::string(200000, 'x')); });
  EXPECT_NE(m.find(path), std::string::npos) << m;
  EXPECT_NE(m.find("No space left on device"), std::string::npos) << m;
  EXPECT_EQ(read_file(path), "previous run\n");
  EXPECT_EQ(count_temporaries(tiny.dir()), 0);

  // A CSV larger than the file system: no file under the final name, no temporary.
  const std::string csv_path = tiny.dir() + "/rows.csv";
  const std::string mc = message_of([&] {
    CsvWriter csv(csv_path, {"t", "a", "b"}, 15);
    for (int i = 0; i < 20000; ++i) csv.row({0.001 * i, std::sin(i), std::cos(i)});
    csv.close();
  });
  EXPECT_NE(mc.find(csv_path), std::string::npos) << mc;
  EXPECT_NE(mc.find("No space left on device"), std::string::npos) << mc;
  EXPECT_FALSE(fs::exists(csv_path));
  EXPECT_EQ(count_temporaries(tiny.dir()), 0);
}

TEST(AtomicWrite, ReadOnlyDirectoryIsAnErrorNamingTheFile) {
  TinyFilesystem ro("io_ro", "64k", true);
  if (!ro.mounted()) GTEST_SKIP() << "cannot mount a read-only tmpfs here (needs root and mount permission)";
  const std::string path = ro.dir() + "/summary.json";
  const std::string m = message_of([&] { write_file_atomic(path, "{}\n"); });
  EXPECT_NE(m.find(path), std::string::npos) << m;
  EXPECT_NE(m.find("Read-only file system"), std::string::npos) << m;
  EXPECT_NE(message_of([&] { CsvWriter csv(ro.dir() + "/x.csv", {"t"}); }).find("x.csv"), std::string::npos);
  EXPECT_FALSE(fs::exists(path));
}

TEST(CsvWriter, RefusesUnexpectedNonFiniteValuesNamingColumnRowAndTime) {
  const std::string d = fresh_dir("csv_nan");
  const std::string m = message_of([&] {
    CsvWriter csv(d + "/s.csv", {"t", "sxy", "p"});
    csv.row({0.0, 1.0, 2.0});
    csv.row({0.5, NAN, 2.0});
  });
  EXPECT_NE(m.find("sxy"), std::string::npos) << m;
  EXPECT_NE(m.find("row 2"), std::string::npos) << m;
  EXPECT_NE(m.find("t = 0.5"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(d + "/s.csv"));
  EXPECT_EQ(count_temporaries(d), 0);
  EXPECT_NE(message_of([&] { CsvWriter(d + "/i.csv", {"t", "x"}).row({1.0, INFINITY}); }).find("x is inf"),
            std::string::npos);
}

TEST(CsvWriter, DeclaredUndefinedIsEmptyAndDeclaredInfiniteIsInf) {
  const std::string d = fresh_dir("csv_declared");
  {
    CsvWriter csv(d + "/a.csv", {"lo", "hi", "K"});
    csv.allow_infinite("hi");
    csv.allow_undefined("K");
    csv.row({0.0, 1.0, 0.5});
    csv.row({1.0, INFINITY, NAN});
  }
  EXPECT_EQ(read_file(d + "/a.csv"), "lo,hi,K\n0,1,0.5\n1,inf,\n");
}

TEST(OutputSet, RerunReplacesThePreviousRunsFilesAsASet) {
  const std::string d = fresh_dir("set");
  {
    OutputSet run1(d);
    write_file_atomic(d + "/a.csv", "1");
    fs::create_directories(d + "/frames");
    write_file_atomic(d + "/frames/f1.vtu", "1");
    write_file_atomic(d + "/checkpoint.bin", "1");
    run1.finish();
  }
  bool complete = false;
  EXPECT_EQ(listed_outputs(d, &complete).size(), 3u);
  EXPECT_TRUE(complete);
  write_file_atomic(d + "/notes.txt", "the user's own file");  // not in the set: kept
  {
    OutputSet run2(d);  // killed before finish(): only its own files remain
    EXPECT_FALSE(fs::exists(d + "/a.csv"));
    EXPECT_FALSE(fs::exists(d + "/frames"));
    write_file_atomic(d + "/b.csv", "2");
  }
  EXPECT_EQ(listed_outputs(d, &complete), std::vector<std::string>{"b.csv"});
  EXPECT_FALSE(complete);
  {
    OutputSet run3(d, {"b.csv"});  // reuses b.csv
    write_file_atomic(d + "/c.csv", "3");
    run3.finish();
  }
  EXPECT_EQ(listed_outputs(d), (std::vector<std::string>{"b.csv", "c.csv"}));
  EXPECT_TRUE(fs::exists(d + "/b.csv"));
  EXPECT_TRUE(fs::exists(d + "/notes.txt"));
  EXPECT_EQ(read_file(d + "/c.csv"), "3");
}

}  // namespace
}  // namespace grainflow

namespace grainflow {
namespace {

TEST(CommandOutputs, DiskFullIsAnErrorNamingTheFileAndLeavesNoPartialFile) {
  test::TinyFilesystem tiny("cli_full", "64k");
  if (!tiny.mounted()) GTEST_SKIP() << "cannot mount a 64 KiB tmpfs here (needs root and mount permission)";
  std::string err;
  const int rc = test::run_grainflow(
      "point -s 'Loading/End time=20' -s Output/Interval=0.001 -o " + tiny.dir() + "/out", nullptr, &err);
  EXPECT_EQ(rc, 4) << err;
  EXPECT_EQ(err, "grainflow point: cannot write " + tiny.dir() + "/out/point.csv: No space left on device\n");
  EXPECT_FALSE(fs::exists(tiny.dir() + "/out/point.csv"));
  EXPECT_EQ(test::count_temporaries(tiny.dir()), 0);
}

TEST(CommandOutputs, ReadOnlyOutputIsAnErrorNamingTheFolder) {
  test::TinyFilesystem ro("cli_ro", "64k", true);
  if (!ro.mounted()) GTEST_SKIP() << "cannot mount a read-only tmpfs here (needs root and mount permission)";
  std::string err;
  EXPECT_EQ(test::run_grainflow("point -o " + ro.dir() + "/out", nullptr, &err), 4) << err;
  EXPECT_EQ(err.rfind("grainflow point: cannot create directory " + ro.dir() + "/out: Read-only file system", 0), 0u) << err;
  EXPECT_EQ(test::run_grainflow("point -o " + ro.dir(), nullptr, &err), 4) << err;
  EXPECT_NE(err.find("Read-only file system"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

TEST(CommandOutputs, RerunIntoAUsedFolderReplacesTheEarlierFilesAsASet) {
  const std::string d = ::testing::TempDir() + "/flow_set_" + std::to_string(getpid());
  fs::remove_all(d);
  std::string err;
  ASSERT_EQ(test::run_grainflow("flow --quiet -s Output/Interval=0.5 -o " + d, nullptr, &err), 0) << err;
  EXPECT_TRUE(fs::exists(d + "/solution.pvd"));
  const auto first = listed_outputs(d);
  EXPECT_GE(first.size(), 6u);
  ASSERT_EQ(test::run_grainflow("flow --quiet -s Output/Interval=0.5 -s Output/VTU=false -o " + d, nullptr, &err), 0) << err;
  EXPECT_FALSE(fs::exists(d + "/solution.pvd"));  // the earlier run's frames went with it
  bool complete = false;
  const auto second = listed_outputs(d, &complete);
  EXPECT_TRUE(complete);
  for (const auto& entry : fs::recursive_directory_iterator(d)) {
    const std::string rel = fs::relative(entry.path(), d).string();
    if (entry.is_regular_file() && rel != OutputSet::list_name()) {
      EXPECT_NE(std::find(second.begin(), second.end(), rel), second.end()) << rel << " is not of the second run";
    }
  }
}

}  // namespace
}  // namespace grainflow

namespace grainflow {
namespace {

// Every command on a full disk and into a read-only folder (docs/reliability.md, "Outputs"):
// exit 4, one line naming a file or folder and the system's reason, no temporary left, and
// every file under its final name complete. The scenes are those of the kill-and-rerun check.
struct FaultCase {
  std::string command, args;
};

std::vector<FaultCase> fault_cases() {
  const std::string scenes = std::string(GRAINFLOW_SOURCE_DIR) + "/tests/faults/";
  return {{"point", "point -s 'Loading/End time=20' -s Output/Interval=0.001"},
          {"dem", "dem " + scenes + "dem.prm --no-progress --resume"},
          {"flow", "flow " + scenes + "flow.prm --quiet"},
          {"calibrate", "calibrate " + scenes + "calibrate.prm --quiet"}};
}

// "" if every file under `dir` is complete, else the first that is not and why: CSV rows end
// in a newline and have the header's columns, JSON parses, VTU/PVD reach their closing tag.
std::string first_incomplete_file(const std::string& dir) {
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const std::string path = entry.path().string(), ext = entry.path().extension().string();
    const std::string text = read_file(path);
    if (ext == ".csv") {
      if (text.empty() || text.back() != '\n') return path + ": does not end with a complete row";
      std::istringstream in(text);
      std::string line;
      std::getline(in, line);
      const auto columns = std::count(line.begin(), line.end(), ',');
      while (std::getline(in, line))
        if (std::count(line.begin(), line.end(), ',') != columns) return path + ": a cut row: " + line;
    } else if (ext == ".json" && !nlohmann::json::accept(text)) {
      return path + ": not complete JSON";
    } else if ((ext == ".vtu" || ext == ".pvd") && text.find("</VTKFile>") == std::string::npos) {
      return path + ": no closing </VTKFile>";
    }
  }
  return "";
}

// The error of a failed write: one line, `grainflow CMD: `, naming `place` and the reason.
void expect_write_error(const std::string& err, const std::string& command, const std::string& place,
                        const std::string& reason) {
  EXPECT_EQ(err.rfind("grainflow " + command + ": ", 0), 0u) << err;
  EXPECT_NE(err.find(place), std::string::npos) << err;
  EXPECT_NE(err.find(reason), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

TEST(CommandOutputs, EveryCommandOnAFullDiskStopsWithNoPartialFile) {
  setenv("OMP_NUM_THREADS", "1", 1);  // the small DEM runs fastest on one thread
  for (const auto& c : fault_cases()) {
    SCOPED_TRACE(c.command);
    // 32 KiB: every command's outputs need more (the DEM's stress.csv and checkpoint, the
    // flow's VTU frames, the sweep's first run), so each fails part way, at some write.
    test::TinyFilesystem tiny("full_" + c.command, "32k");
    if (!tiny.mounted()) GTEST_SKIP() << "cannot mount a 32 KiB tmpfs here (needs root and mount permission)";
    const std::string out = tiny.dir() + "/out";
    std::string err;
    EXPECT_EQ(test::run_grainflow(c.args + " -o " + out, nullptr, &err), 4) << err;
    expect_write_error(err, c.command, out, "No space left on device");
    EXPECT_EQ(test::count_temporaries(tiny.dir()), 0);
    EXPECT_EQ(first_incomplete_file(tiny.dir()), "");
    if (c.command == "dem" && fs::exists(out + "/checkpoint.bin")) {
      // The checkpoint left behind is complete: the same run resumes from it elsewhere.
      const std::string copy = ::testing::TempDir() + "/full_dem_resume_" + std::to_string(getpid());
      fs::remove_all(copy);
      fs::copy(out, copy, fs::copy_options::recursive);
      EXPECT_EQ(test::run_grainflow(c.args + " -o " + copy, nullptr, &err), 0) << err;
      EXPECT_TRUE(fs::exists(copy + "/summary.json"));
      fs::remove_all(copy);
    }
  }
}

TEST(CommandOutputs, EveryCommandIntoAReadOnlyFolderStopsNamingIt) {
  for (const auto& c : fault_cases()) {
    SCOPED_TRACE(c.command);
    test::TinyFilesystem ro("ro_" + c.command, "64k", true);
    if (!ro.mounted()) GTEST_SKIP() << "cannot mount a read-only tmpfs here (needs root and mount permission)";
    for (const std::string& out : {ro.dir() + "/out", ro.dir()}) {
      std::string err;
      EXPECT_EQ(test::run_grainflow(c.args + " -o " + out, nullptr, &err), 4) << err;
      expect_write_error(err, c.command, out, "Read-only file system");
    }
    EXPECT_TRUE(fs::is_empty(ro.dir()));
  }
}

}  // namespace
}  // namespace grainflow
