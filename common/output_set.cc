#include "common/output_set.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>

#include "common/io.h"

namespace grainflow {

namespace fs = std::filesystem;

namespace {

constexpr const char* kIncomplete = "# grainflow output set: incomplete";
constexpr const char* kComplete = "# grainflow output set: complete";

std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}

std::string normal(const std::string& p) { return fs::absolute(fs::path(p)).lexically_normal().string(); }

// A listed name is used only if it stays inside the folder.
bool safe_relative(const std::string& rel) {
  if (rel.empty() || rel[0] == '/') return false;
  for (const auto& part : fs::path(rel))
    if (part == "..") return false;
  return true;
}

}  // namespace

struct OutputSet::Impl {
  std::string dir, dir_abs;
  std::set<std::string> written;
  int list_fd = -1;
  bool finished = false;

  void note(const std::string& abs) {
    if (abs.size() <= dir_abs.size() + 1 || abs.compare(0, dir_abs.size(), dir_abs) != 0 || abs[dir_abs.size()] != '/')
      return;
    const std::string rel = abs.substr(dir_abs.size() + 1);
    if (rel == list_name() || !written.insert(rel).second) return;
    if (list_fd >= 0) {
      const std::string line = rel + "\n";
      if (::write(list_fd, line.data(), line.size()) != ssize_t(line.size())) {
        // The list is a convenience for the next run; a failure here shows in the outputs'
        // own writes, which are checked.
      }
    }
  }
};

namespace {
OutputSet::Impl*& active() {
  static OutputSet::Impl* a = nullptr;
  return a;
}
}  // namespace

std::vector<std::string> listed_outputs(const std::string& dir, bool* complete) {
  std::vector<std::string> out;
  if (complete) *complete = false;
  std::ifstream in(dir + "/" + OutputSet::list_name());
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (first && complete) *complete = line == kComplete;
    first = false;
    if (line.empty() || line[0] == '#') continue;
    if (safe_relative(line)) out.push_back(line);
  }
  return out;
}

OutputSet::OutputSet(const std::string& dir, const std::vector<std::string>& keep) : impl_(std::make_unique<Impl>()) {
  make_directories(dir);
  impl_->dir = dir;
  impl_->dir_abs = normal(dir);
  const bool keep_all = std::find(keep.begin(), keep.end(), "*") != keep.end();
  auto kept = [&](const std::string& rel) {
    for (const auto& k : keep)
      if (rel == k || (!k.empty() && k.back() == '/' && rel.compare(0, k.size(), k) == 0)) return true;
    return false;
  };
  std::vector<std::string> carried;
  for (const auto& rel : listed_outputs(dir)) {
    if (keep_all || kept(rel)) {
      carried.push_back(rel);
      continue;
    }
    std::error_code ec;
    fs::remove(fs::path(dir) / rel, ec);
    // Empty subfolders the previous run made (plots/, VTU series) go with their files.
    for (fs::path p = fs::path(rel).parent_path(); !p.empty(); p = p.parent_path())
      if (!fs::remove(fs::path(dir) / p, ec)) break;
  }
  // The new list starts with what is carried over (still there, so still part of the set).
  std::string text = std::string(kIncomplete) + "\n";
  for (const auto& rel : carried)
    if (fs::exists(fs::path(dir) / rel)) text += rel + "\n", impl_->written.insert(rel);
  write_file_atomic(dir + "/" + list_name(), text);
  impl_->list_fd = ::open((dir + "/" + list_name()).c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  std::lock_guard<std::mutex> lock(registry_mutex());
  active() = impl_.get();
}

OutputSet::~OutputSet() {
  {
    std::lock_guard<std::mutex> lock(registry_mutex());
    if (active() == impl_.get()) active() = nullptr;
  }
  if (impl_->list_fd >= 0) ::close(impl_->list_fd);
}

void OutputSet::finish() {
  std::string text = std::string(kComplete) + "\n";
  {
    std::lock_guard<std::mutex> lock(registry_mutex());
    if (impl_->list_fd >= 0) ::close(impl_->list_fd);
    impl_->list_fd = -1;
    for (const auto& rel : impl_->written)
      if (fs::exists(fs::path(impl_->dir) / rel)) text += rel + "\n";
    if (active() == impl_.get()) active() = nullptr;
    impl_->finished = true;
  }
  write_file_atomic(impl_->dir + "/" + list_name(), text);
}

std::vector<std::string> OutputSet::files() const {
  std::lock_guard<std::mutex> lock(registry_mutex());
  return {impl_->written.begin(), impl_->written.end()};
}

void note_written(const std::string& path) {
  std::lock_guard<std::mutex> lock(registry_mutex());
  if (active()) active()->note(normal(path));
}

}  // namespace grainflow
