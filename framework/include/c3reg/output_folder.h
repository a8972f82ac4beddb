// What c3reg may write over: an output never equals or contains one of the run's inputs, and `--overwrite`
// replaces only a folder c3reg itself wrote, which a marker file in it identifies. Staging folders and temporary
// files carry short hidden names (so any legal output name stays legal) that a later run can recognise and remove
// once the process that made them is gone.
#pragma once

#include <string>
#include <vector>

namespace c3reg {

// The marker file c3reg writes into every output folder it makes.
constexpr const char* kOutputMarkerName = ".c3reg-output";

void write_output_marker(const std::string& dir);  // Error naming the folder when it cannot be written
bool is_c3reg_output(const std::string& dir);       // a folder holding the marker

// Error naming OUT and the input when OUT is, or is a folder above, any of `inputs` (files or folders, compared
// after resolving symbolic links and ".."). `what` names the option for the message, e.g. "--out".
void refuse_output_over_inputs(const std::string& out, const std::vector<std::string>& inputs,
                               const std::string& what = "--out");

// Whether a new output folder may be put at OUT: nothing there, or (with `overwrite`) an empty folder or a folder
// c3reg wrote. Error naming OUT otherwise (a file, a folder of someone else's, or any existing folder without
// `overwrite`); nothing is touched.
void check_output_folder_replaceable(const std::string& out, bool overwrite);

// The same for an output file: Error naming OUT when it is (or is above) an input, when it is a folder, or when it
// exists and `overwrite` is false ("exists; pass --overwrite to replace it"), before any work.
void check_output_file_replaceable(const std::string& out, bool overwrite, const std::vector<std::string>& inputs);

// Hidden names of c3reg's own temporary files and folders in `dir` (PID: this process's id, N: a counter).
std::string temp_file_name(const std::string& dir);    // dir/.c3reg-tmp-PID-N@HOST
std::string staging_dir_name(const std::string& dir);  // dir/.c3reg-stage-PID-N@HOST
std::string retired_dir_name(const std::string& dir);  // dir/.c3reg-old-PID-N@HOST (a replaced folder, before removal)
bool is_c3reg_temp_name(const std::string& file_name);  // one of the three above (the name only)

// Removes from `dir` the temporary files and staging folders (only those holding the marker) left by c3reg
// processes that no longer run, e.g. after a SIGKILL. Returns how many were removed; never throws.
int remove_stale_temporaries(const std::string& dir) noexcept;

}  // namespace c3reg
