// Finds and loads plugin libraries, refusing any whose handshake does not match this build exactly.
#include <dirent.h>
#include <dlfcn.h>
#include <sys/stat.h>

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <cstring>

#include "c3reg/error.h"
#include "c3reg/plugin.h"

#ifndef C3REG_BUILD_PLUGIN_DIR
#define C3REG_BUILD_PLUGIN_DIR ""
#endif

namespace c3reg {

namespace {

bool is_dir(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::vector<std::string> libraries_in(const std::string& dir) {
  std::vector<std::string> out;
  DIR* d = opendir(dir.c_str());
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    std::string name = e->d_name;
    if (name.size() > 3 && name.compare(name.size() - 3, 3, ".so") == 0 && name.rfind("lib", 0) == 0)
      out.push_back(dir + "/" + name);
  }
  closedir(d);
  std::sort(out.begin(), out.end());  // a stable order makes duplicate errors reproducible
  return out;
}

std::vector<std::string> split_path_list(const char* text) {
  std::vector<std::string> out;
  if (!text) return out;
  std::string s = text;
  std::size_t start = 0;
  while (start <= s.size()) {
    std::size_t end = s.find(':', start);
    if (end == std::string::npos) end = s.size();
    if (end > start) out.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

std::vector<std::string> search_dirs(const std::vector<std::string>& extra_dirs) {
  std::vector<std::string> dirs = default_plugin_dirs();
  dirs.insert(dirs.end(), extra_dirs.begin(), extra_dirs.end());
  for (const auto& d : split_path_list(std::getenv("C3REG_PLUGIN_PATH"))) dirs.push_back(d);
  return dirs;
}

}  // namespace

std::vector<std::string> default_plugin_dirs() {
  // An installed libc3reg_core.so finds its plugins beside itself, in <libdir>/c3reg/plugins, wherever the prefix
  // was put (`cmake --install --prefix` may differ from the configured one); the library of a build tree has no
  // such folder and uses the build tree's. Only one of the two is used, so the copies never duplicate each other.
  Dl_info self{};
  if (dladdr(reinterpret_cast<void*>(&default_plugin_dirs), &self) && self.dli_fname) {
    std::string lib = self.dli_fname;
    const auto slash = lib.find_last_of('/');
    const std::string installed = (slash == std::string::npos ? "." : lib.substr(0, slash)) + "/c3reg/plugins";
    if (is_dir(installed)) {
      char resolved[PATH_MAX];  // "prefix/bin/../lib/..." (found through the program's RPATH) reads as prefix/lib/...
      return {realpath(installed.c_str(), resolved) ? std::string(resolved) : installed};
    }
  }
  const char* build = C3REG_BUILD_PLUGIN_DIR;
  if (*build && is_dir(build)) return {build};
  return {};
}

void load_plugin_library(Registry* registry, const std::string& path) {
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) fail("cannot load plugin " + path + ": " + dlerror());
  auto entry = reinterpret_cast<c3reg_plugin_entry_fn>(dlsym(handle, C3REG_PLUGIN_ENTRY_SYMBOL));
  if (!entry) {
    dlclose(handle);
    fail("plugin " + path + " has no entry point '" C3REG_PLUGIN_ENTRY_SYMBOL
         "': it is not a c3reg plugin (define one with C3REG_DEFINE_PLUGIN)");
  }
  const c3reg_plugin_descriptor* d = entry();
  // The size and ABI version are read first: they are the only fields whose position every version agrees on.
  if (!d || d->struct_size < 2 * sizeof(uint32_t)) {
    dlclose(handle);
    fail("plugin " + path + " returned no valid descriptor from '" C3REG_PLUGIN_ENTRY_SYMBOL "'");
  }
  if (d->abi_version != C3REG_PLUGIN_ABI_VERSION || d->struct_size != sizeof(c3reg_plugin_descriptor)) {
    std::string msg = "plugin " + path + " was built for c3reg plugin ABI version " + std::to_string(d->abi_version) +
                      ", but this c3reg has ABI version " + std::to_string(C3REG_PLUGIN_ABI_VERSION) +
                      "; rebuild the plugin against this c3reg";
    dlclose(handle);
    fail(msg);
  }
  if (d->api_version > C3REG_PLUGIN_API_VERSION) {
    std::string msg = "plugin " + path + " needs c3reg plugin API version " + std::to_string(d->api_version) +
                      ", newer than this c3reg's " + std::to_string(C3REG_PLUGIN_API_VERSION) + "; update c3reg";
    dlclose(handle);
    fail(msg);
  }
  if (!d->build_signature || std::strcmp(d->build_signature, C3REG_BUILD_SIGNATURE) != 0) {
    std::string msg = "plugin " + path + " was built with '" + (d->build_signature ? d->build_signature : "?") +
                      "' but c3reg with '" C3REG_BUILD_SIGNATURE "'; rebuild the plugin with the same compiler and flags";
    dlclose(handle);
    fail(msg);
  }
  char error[1024] = {0};
  registry->set_current_library(path);
  int status = 0;
  try {
    status = d->register_components(registry, error, sizeof error);
  } catch (...) {
    registry->set_current_library("");
    throw;  // a duplicate component (Registry::add) already names both files
  }
  registry->set_current_library("");
  if (status != 0) fail("plugin " + path + " failed to register its components: " + error);
  registry->note_library(path);
  // The handle stays open for the life of the process: factories and vtables live in the library.
}

void load_plugins(Registry* registry, const std::vector<std::string>& extra_dirs) {
  std::vector<std::string> dirs = search_dirs(extra_dirs);
  std::vector<std::string> seen;
  for (const auto& dir : dirs) {
    if (!is_dir(dir)) continue;
    for (const auto& lib : libraries_in(dir)) {
      // The same file reached through two folders (e.g. plugin_paths and C3REG_PLUGIN_PATH) loads once.
      char real[4096];
      std::string key = realpath(lib.c_str(), real) ? std::string(real) : lib;
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
      seen.push_back(key);
      // A registry that already holds this library (an earlier call) keeps it; loading again would duplicate it.
      const auto loaded = registry->loaded_libraries();
      if (std::find(loaded.begin(), loaded.end(), lib) != loaded.end()) continue;
      try {
        load_plugin_library(registry, lib);
      } catch (const Error& e) {
        std::string searched;
        for (const auto& d : dirs) searched += (searched.empty() ? "" : ", ") + d;
        throw Error(std::string(e.what()) + " (plugin folders searched: " + searched + ")");
      }
    }
  }
}

}  // namespace c3reg
