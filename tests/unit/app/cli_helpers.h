// Running the grainflow executable from a test, and a small or read-only file system to
// write into (a tmpfs mounted by the test when it runs as root and may mount).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace grainflow::test {

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `grainflow ARGS`; stdout and stderr go to *out (if given); returns the exit code.
inline int run_grainflow(const std::string& args, std::string* out = nullptr, std::string* err = nullptr) {
  const std::string base = ::testing::TempDir() + "/grainflow_cli_" + std::to_string(getpid());
  const int rc = std::system((std::string(GRAINFLOW_BINARY) + " " + args + " > " + base + ".out 2> " + base + ".err").c_str());
  if (out) *out = read_file(base + ".out") + read_file(base + ".err");
  if (err) *err = read_file(base + ".err");
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
}

/// A tmpfs of `size` ("64k") at a fresh directory, read-only if asked; unmounted on
/// destruction. mounted() is false where mounting is not permitted (then skip).
class TinyFilesystem {
 public:
  TinyFilesystem(const std::string& name, const std::string& size, bool read_only = false)
      : dir_(::testing::TempDir() + "/" + name + "_" + std::to_string(getpid())) {
    std::filesystem::create_directories(dir_);
    if (geteuid() != 0) return;
    const std::string opts = "size=" + size + (read_only ? ",ro" : "");
    mounted_ = std::system(("mount -t tmpfs -o " + opts + " tmpfs " + dir_ + " 2>/dev/null").c_str()) == 0;
  }
  ~TinyFilesystem() {
    if (mounted_) std::system(("umount " + dir_).c_str());
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  bool mounted() const { return mounted_; }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  bool mounted_ = false;
};

/// Files in `dir` (recursively) whose name ends in ".tmp".
inline int count_temporaries(const std::string& dir) {
  int n = 0;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec); !ec && it != std::filesystem::end(it); ++it)
    if (it->path().extension() == ".tmp") ++n;
  return n;
}

}  // namespace grainflow::test
