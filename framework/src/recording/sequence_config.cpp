// Loading a sequence config from a YAML file or a C3VD working folder.
#include "c3reg/recording/sequence_config.h"

#include <filesystem>

#include "c3reg/error.h"
#include "c3reg/recording/c3vd_folder.h"

namespace c3reg {

Config load_sequence_config(const std::string& path, const std::vector<std::string>& overrides) {
  if (is_c3vd_folder(path)) return load_c3vd_folder(path, overrides);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    fail(path + ": a folder without config.ini; expected a YAML sequence config or a C3VD working folder");
  return Config::load(path, overrides);
}

}  // namespace c3reg
