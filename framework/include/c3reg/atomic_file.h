// Files and folders that appear whole or not at all: written under a short hidden temporary name in the same folder
// (output_folder.h), then renamed into place. An interrupted or failed run leaves the previous content untouched.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace c3reg {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // opens DIR/.c3reg-tmp-<pid>-<n>@<host> for writing (Error naming PATH if not)
  ~AtomicFile();                          // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  std::FILE* stream() { return stream_; }
  void write(const std::string& text);
  void commit();  // flush, fsync, rename over PATH (Error naming PATH on a full or read-only disk)

 private:
  std::string path_, temp_path_;
  std::FILE* stream_ = nullptr;
  bool committed_ = false;
  int slot_ = -1;
};

// A fresh output folder built as PARENT/.c3reg-stage-<pid>-<n>@<host> (holding the output marker from the start) and renamed
// to DIR at commit(). If DIR exists and `replace` is false the constructor refuses (so an earlier result is never
// lost); with `replace` it refuses a file or a folder c3reg did not write (check_output_folder_replaceable), and the
// old folder is removed only after the new one is complete. Staging folders of killed runs in PARENT are removed.
class StagedDir {
 public:
  StagedDir(std::string final_dir, bool replace);
  ~StagedDir();  // removes the staging folder unless committed
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;
  const std::string& path() const { return staging_; }  // write here
  const std::string& final_path() const { return final_; }
  void commit();

 private:
  std::string final_, staging_;
  bool replace_, committed_ = false;
  int slot_ = -1;
};

// Removes every staging folder and temporary file still open, for a program that is being interrupted
// (SIGINT, SIGTERM): destructors do not run then. Returns the final paths of the folders that were being made.
// Not for a signal handler (it allocates and takes a lock): interrupt.h runs it on a thread of its own.
std::vector<std::string> remove_staged_outputs() noexcept;

// The whole of `text` into PATH through an AtomicFile: a reader sees the old file or the new one, never half.
void write_file_atomically(const std::string& path, const std::string& text);

bool path_exists(const std::string& path);
void make_dirs(const std::string& path);  // mkdir -p; Error naming the path on failure
std::string parent_dir(const std::string& path);
std::string join_path(const std::string& dir, const std::string& name);  // name unchanged if absolute

}  // namespace c3reg
