// Whole-or-nothing files and folders (see atomic_file.h for why).
#include "c3reg/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>

#include "c3reg/error.h"
#include "c3reg/output_folder.h"

namespace c3reg {

namespace fs = std::filesystem;

namespace {
// What is being staged right now, so an interrupted program can remove it (see interrupt.h: the removal runs on a
// thread of its own, not in the signal handler).
struct Staged {
  std::string temp, final_path;
  bool folder;
};
std::mutex g_staged_mutex;
std::map<int, Staged> g_staged;
int g_next_slot = 0;

int register_staged(const std::string& temp, const std::string& final_path, bool folder) {
  std::lock_guard<std::mutex> lock(g_staged_mutex);
  g_staged[g_next_slot] = {temp, final_path, folder};
  return g_next_slot++;
}
void unregister_staged(int slot) {
  std::lock_guard<std::mutex> lock(g_staged_mutex);
  g_staged.erase(slot);
}
// Renames into place under the lock, so an interrupt's cleanup never removes a result half-way through its rename;
// false when that cleanup has already removed the temporary.
bool still_staged(int slot) { return g_staged.count(slot) != 0; }
}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), temp_path_(temp_file_name(parent_dir(path_))) {
  stream_ = std::fopen(temp_path_.c_str(), "wb");
  if (!stream_) fail(path_ + ": cannot write: " + std::strerror(errno));
  slot_ = register_staged(temp_path_, path_, false);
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
  std::lock_guard<std::mutex> lock(g_staged_mutex);
  if (!still_staged(slot_)) fail(path_ + ": not written: the program is being interrupted");
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) fail(path_ + ": cannot rename into place: " + std::strerror(errno));
  committed_ = true;
}

StagedDir::StagedDir(std::string final_dir, bool replace) : final_(std::move(final_dir)), replace_(replace) {
  while (final_.size() > 1 && final_.back() == '/') final_.pop_back();
  check_output_folder_replaceable(final_, replace_);
  const std::string parent = parent_dir(final_);
  remove_stale_temporaries(parent);  // what a killed run left here
  staging_ = staging_dir_name(parent);
  make_dirs(staging_);
  slot_ = register_staged(staging_, final_, true);
  write_output_marker(staging_);  // first: it is what lets a later run recognise and remove a stale staging folder
}

StagedDir::~StagedDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
  unregister_staged(slot_);
}

std::vector<std::string> remove_staged_outputs() noexcept {
  std::vector<std::string> removed_folders;
  try {
    std::lock_guard<std::mutex> lock(g_staged_mutex);
    for (const auto& [slot, staged] : g_staged) {
      std::error_code ec;
      // A worker thread may still be writing into the folder: try again until it is gone.
      for (int attempt = 0; attempt < 20 && fs::exists(fs::symlink_status(staged.temp, ec)); ++attempt)
        fs::remove_all(staged.temp, ec);
      if (staged.folder) removed_folders.push_back(staged.final_path);
    }
    g_staged.clear();  // committed or not, nothing is removed twice
  } catch (...) {
  }
  return removed_folders;
}

void StagedDir::commit() {
  std::error_code ec;
  std::lock_guard<std::mutex> lock(g_staged_mutex);
  if (!still_staged(slot_)) fail(final_ + ": not written: the program is being interrupted");
  if (path_exists(final_)) {
    check_output_folder_replaceable(final_, replace_);  // it may have changed during the run
    // Move the old result aside first, so a failing rename can put it back: nothing that was there is lost.
    std::string old = retired_dir_name(parent_dir(final_));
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

void write_file_atomically(const std::string& path, const std::string& text) {
  AtomicFile f(path);
  f.write(text);
  f.commit();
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
