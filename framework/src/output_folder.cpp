// Output folders c3reg may write over, and the temporaries it leaves when killed (see output_folder.h for why).
#include "c3reg/output_folder.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "c3reg/error.h"

namespace c3reg {

namespace fs = std::filesystem;

namespace {

constexpr const char* kTempPrefixes[] = {".c3reg-tmp-", ".c3reg-stage-", ".c3reg-old-"};

// This machine's name, in every temporary's name: on a filesystem that several machines share (a cluster's sweep
// folder) a PID says nothing about a process of another machine, so only this machine's leftovers are judged.
const std::string& this_host() {
  static const std::string host = [] {
    char name[256] = {0};
    if (gethostname(name, sizeof name - 1) != 0 || !name[0]) return std::string("localhost");
    std::string h(name);
    for (char& c : h)
      if (c == '/' || c == '@') c = '_';
    return h;
  }();
  return host;
}

std::string hidden_name(const std::string& dir, const char* prefix) {
  static std::atomic<int> counter{0};
  return (fs::path(dir.empty() ? "." : dir) /
          (prefix + std::to_string(getpid()) + "-" + std::to_string(counter++) + "@" + this_host()))
      .string();
}

// The PID in a temporary's name, or 0 when the name is not one of c3reg's: PREFIX PID-N@HOST, or PREFIX PID-N as
// earlier versions wrote it (taken as this machine's). *host is the name's host ("" without one).
long pid_of_temp_name(const std::string& name, std::string* host = nullptr) {
  for (const char* prefix : kTempPrefixes) {
    const std::size_t n = std::strlen(prefix);
    if (name.compare(0, n, prefix) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + n, &end, 10);
    if (pid > 0 && end && *end == '-' && end[1] >= '0' && end[1] <= '9') {
      char* end2 = nullptr;
      std::strtol(end + 1, &end2, 10);
      if (end2 && *end2 == '\0') {
        if (host) host->clear();
        return pid;
      }
      if (end2 && *end2 == '@' && end2[1] != '\0') {
        if (host) *host = end2 + 1;
        return pid;
      }
    }
  }
  return 0;
}

bool process_gone(long pid) { return pid != getpid() && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH; }

fs::path resolved(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) p = fs::absolute(path, ec).lexically_normal();
  // "a/b/" and "a/b" are one folder.
  if (!p.has_filename() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  return p;
}

// OUT is INPUT or a folder above it.
bool same_or_above(const fs::path& out, const fs::path& input) {
  auto o = out.begin(), i = input.begin();
  for (; o != out.end(); ++o, ++i) {
    if (i == input.end() || *o != *i) return false;
  }
  return true;
}

}  // namespace

void write_output_marker(const std::string& dir) {
  const std::string path = (fs::path(dir) / kOutputMarkerName).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  bool ok = f && std::fputs("c3reg wrote this folder; `--overwrite` may replace it as a whole.\n", f) >= 0;
  if (f) ok = std::fclose(f) == 0 && ok;
  if (!ok) fail(dir + ": cannot write into the output folder: " + std::strerror(errno));
}

bool is_c3reg_output(const std::string& dir) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(dir) / kOutputMarkerName, ec);
}

void refuse_output_over_inputs(const std::string& out, const std::vector<std::string>& inputs, const std::string& what) {
  const fs::path o = resolved(out);
  for (const auto& input : inputs) {
    if (input.empty()) continue;
    const fs::path i = resolved(input);
    if (same_or_above(o, i))
      fail(out + ": " + what + " " + (o == i ? "is" : "contains") + " an input of this run (" + input +
           "); an output never replaces what the run reads, so choose another " + what);
  }
}

void check_output_folder_replaceable(const std::string& out, bool overwrite) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(out, ec);
  if (!fs::exists(st)) return;
  if (!fs::is_directory(st))
    fail(out + ": exists and is not a folder; c3reg writes a folder there and never replaces a file with one, so "
               "choose another output folder");
  if (!overwrite) fail(out + ": already exists; choose another output folder or pass --overwrite to replace it");
  if (fs::is_empty(out, ec) || is_c3reg_output(out)) return;
  fail(out + ": is not a folder c3reg wrote (it holds no " + kOutputMarkerName +
       "), so --overwrite does not replace it; choose another output folder, or remove it yourself");
}

void check_output_file_replaceable(const std::string& out, bool overwrite, const std::vector<std::string>& inputs) {
  refuse_output_over_inputs(out, inputs);
  std::error_code ec;
  if (fs::is_directory(out, ec)) fail(out + ": is a folder; give a file name for the output");
  if (!overwrite && fs::exists(fs::symlink_status(out, ec)))
    fail(out + ": exists; pass --overwrite to replace it (nothing was written)");
}

std::string temp_file_name(const std::string& dir) { return hidden_name(dir, kTempPrefixes[0]); }
std::string staging_dir_name(const std::string& dir) { return hidden_name(dir, kTempPrefixes[1]); }
std::string retired_dir_name(const std::string& dir) { return hidden_name(dir, kTempPrefixes[2]); }
bool is_c3reg_temp_name(const std::string& file_name) { return pid_of_temp_name(file_name) != 0; }

int remove_stale_temporaries(const std::string& dir) noexcept {
  int removed = 0;
  std::error_code ec;
  fs::directory_iterator it(dir.empty() ? "." : dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::string host;
    const long pid = pid_of_temp_name(name, &host);
    if (pid == 0 || (!host.empty() && host != this_host()) || !process_gone(pid)) continue;
    std::error_code e2;
    const fs::file_status st = it->symlink_status(e2);
    const bool stale_file = name.compare(0, 11, kTempPrefixes[0]) == 0 && fs::is_regular_file(st);
    const bool stale_dir = fs::is_directory(st) && is_c3reg_output(it->path().string());
    if (stale_file ? fs::remove(it->path(), e2) : stale_dir && fs::remove_all(it->path(), e2) > 0) ++removed;
  }
  return removed;
}

}  // namespace c3reg
