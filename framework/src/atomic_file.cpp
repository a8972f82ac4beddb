// Whole-or-nothing files and folders (see atomic_file.h for why).
#include "c3reg/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "c3reg/error.h"

namespace c3reg {

namespace fs = std::filesystem;

namespace {
// Paths being staged right now, so an interrupted program can remove them (fixed-size: no allocation in a handler).
constexpr int kMaxStaged = 64;
char g_staged[kMaxStaged][4096];
std::atomic<bool> g_staged_used[kMaxStaged];

int register_staged(const std::string& path) {
  for (int i = 0; i < kMaxStaged; ++i) {
    bool expected = false;
    if (path.size() < sizeof g_staged[i] && g_staged_used[i].compare_exchange_strong(expected, true)) {
      std::memcpy(g_staged[i], path.c_str(), path.size() + 1);
      return i;
    }
  }
  return -1;
}
void unregister_staged(int slot) {
  if (slot >= 0) g_staged_used[slot] = false;
}

std::string temp_name(const std::string& path) {
  static std::atomic<int> counter{0};
  return path + ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
}
}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), temp_path_(temp_name(path_)) {
  stream_ = std::fopen(temp_path_.c_str(), "wb");
  if (!stream_) fail(path_ + ": cannot write: " + std::strerror(errno));
  slot_ = register_staged(temp_path_);
}

AtomicFile::~AtomicFile() {
  if (stream_) std::fclose(stream_);
  if (!committed_) std::remove(temp_path_.c_str());
  unregister_staged(slot_);
}

void AtomicFile::write(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), stream_) != text.size())
    fail(path_ + ": cannot write: " + std::strerror(errno));
}

void AtomicFile::commit() {
  bool ok = std::fflush(stream_) == 0 && fsync(fileno(stream_)) == 0;
  int err = errno;
  ok = (std::fclose(stream_) == 0) && ok;
  stream_ = nullptr;
  if (!ok) fail(path_ + ": cannot write (disk full or read-only?): " + std::strerror(err));
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) fail(path_ + ": cannot rename into place: " + std::strerror(errno));
  committed_ = true;
}

StagedDir::StagedDir(std::string final_dir, bool replace) : final_(std::move(final_dir)), replace_(replace) {
  while (final_.size() > 1 && final_.back() == '/') final_.pop_back();
  if (path_exists(final_) && !replace_)
    fail(final_ + ": already exists; choose another output folder or pass --overwrite to replace it");
  staging_ = temp_name(final_);
  make_dirs(staging_);
  slot_ = register_staged(staging_);
}

StagedDir::~StagedDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
  unregister_staged(slot_);
}

void remove_staged_outputs() noexcept {
  for (int i = 0; i < kMaxStaged; ++i)
    if (g_staged_used[i]) {
      std::error_code ec;
      fs::remove_all(g_staged[i], ec);
    }
}

void StagedDir::commit() {
  std::error_code ec;
  if (path_exists(final_)) {
    // Move the old result aside first, so a failing rename can put it back: nothing that was there is lost.
    std::string old = temp_name(final_ + ".old");
    fs::rename(final_, old, ec);
    if (ec) fail(final_ + ": cannot replace: " + ec.message());
    fs::rename(staging_, final_, ec);
    if (ec) {
      fs::rename(old, final_);
      fail(final_ + ": cannot move the new result into place: " + ec.message());
    }
    fs::remove_all(old, ec);
  } else {
    fs::rename(staging_, final_, ec);
    if (ec) fail(final_ + ": cannot move the new result into place: " + ec.message());
  }
  committed_ = true;
}

bool path_exists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

void make_dirs(const std::string& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) fail(path + ": cannot create folder: " + ec.message());
}

std::string parent_dir(const std::string& path) {
  fs::path p = fs::path(path).parent_path();
  return p.empty() ? "." : p.string();
}

std::string join_path(const std::string& dir, const std::string& name) {
  if (name.empty() || name[0] == '/' || dir.empty()) return name;
  return (fs::path(dir) / name).lexically_normal().string();
}

}  // namespace c3reg
