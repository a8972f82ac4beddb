// The plugin ABI and the component registry.
//
// A plugin is a shared library exporting one function, c3reg_plugin_entry, that returns a descriptor. The loader
// checks the descriptor (its size, the exact ABI version, the compiler and Eigen's alignment: whatever makes two
// builds incompatible) before it calls anything C++ in the library, and refuses a mismatch with a message naming
// the file and both versions. Only then does it call register_components, which adds factories to the registry.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <cstdio>  // C3REG_DEFINE_PLUGIN writes its error with snprintf
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "c3reg/component.h"
#include "c3reg/params.h"

namespace YAML {
class Node;
}

// Bump when any public interface, struct layout or registry type changes. 2: Renderer::render_occlusion.
// 3: Loss::target_needs, Loss::prepare and the prepared Loss::cost. 4: Loss::calibrated_edge_error_px.
// 5: KeyframeInput::mask.
#define C3REG_PLUGIN_ABI_VERSION 5u
// Bump when something is added compatibly; a plugin may be built against an older API than the loader's.
#define C3REG_PLUGIN_API_VERSION 1u

#define C3REG_STRINGIFY2(x) #x
#define C3REG_STRINGIFY(x) C3REG_STRINGIFY2(x)
#define C3REG_BUILD_SIGNATURE \
  "gcc-abi=" C3REG_STRINGIFY(__GXX_ABI_VERSION) ";eigen-align=" C3REG_STRINGIFY(EIGEN_MAX_ALIGN_BYTES)

namespace c3reg {

class Registry;

using ComponentFactory = std::function<std::unique_ptr<Component>(const Params& params)>;

struct ComponentInfo {
  ComponentKind kind = ComponentKind::Loss;
  std::string name;
  std::string doc;  // what it does; losses give their formula here
  std::vector<ParamSpec> params;
  ComponentFactory create;
  std::string library;  // file it came from (filled in by the loader)
};

}  // namespace c3reg

extern "C" {
struct c3reg_plugin_descriptor {
  uint32_t struct_size;   // sizeof(c3reg_plugin_descriptor) as the plugin saw it
  uint32_t abi_version;   // must equal the loader's C3REG_PLUGIN_ABI_VERSION
  uint32_t api_version;   // may be older than the loader's
  const char* build_signature;  // C3REG_BUILD_SIGNATURE of the plugin's build
  const char* plugin_name;
  // Adds components; returns 0 on success, or non-zero with a message in error (never throws).
  int (*register_components)(c3reg::Registry* registry, char* error, std::size_t error_size);
};
typedef const c3reg_plugin_descriptor* (*c3reg_plugin_entry_fn)();
}

#define C3REG_PLUGIN_ENTRY_SYMBOL "c3reg_plugin_entry"

namespace c3reg {

class Registry {
 public:
  // Adds a component; two with the same kind and name are an Error naming both libraries.
  void add(ComponentInfo info);
  const ComponentInfo* find(ComponentKind kind, const std::string& name) const;
  std::vector<const ComponentInfo*> list(ComponentKind kind) const;
  std::vector<std::string> names(ComponentKind kind) const;
  // Looks up `name` (Error with the nearest name and the list of loaded ones if unknown) and makes one.
  template <class T>
  std::unique_ptr<T> create(const std::string& name, const Params& params) const {
    const ComponentInfo& info = require(T::kKind, name);
    std::unique_ptr<Component> made = info.create(params);
    return std::unique_ptr<T>(static_cast<T*>(made.release()));  // the kind was checked by require()
  }
  const ComponentInfo& require(ComponentKind kind, const std::string& name) const;

  // Set by the loader while a library registers, so duplicates can name both files.
  void set_current_library(std::string path) { current_library_ = std::move(path); }
  std::vector<std::string> loaded_libraries() const { return libraries_; }
  void note_library(const std::string& path) { libraries_.push_back(path); }
  // What the loader could not load (a library it refused, a plugin folder that is not one), one message each: a
  // warning for the program to print, and part of the error when a component that is not there is asked for.
  const std::vector<std::string>& load_problems() const { return load_problems_; }
  void note_load_problem(std::string message) { load_problems_.push_back(std::move(message)); }

 private:
  std::map<std::pair<int, std::string>, ComponentInfo> components_;
  std::string current_library_;
  std::vector<std::string> libraries_, load_problems_;
};

// The component's declared defaults, with `values` (a YAML mapping, may be null) taking precedence: for programs
// that make a component without a config file (synth, bench). Error naming the key if a value does not parse.
Params default_params(const ComponentInfo& info);
Params default_params(const ComponentInfo& info, const YAML::Node& values);

// Loads every lib*.so in the folders, in order: the default folder (see default_plugin_dirs), then `extra_dirs`
// (the config's plugin_paths), then each folder of $C3REG_PLUGIN_PATH (colon-separated). A library without the entry
// point, with another ABI or build signature, not a whole shared library of this machine (checked before dlopen,
// which would crash on a truncated file), or whose registration fails, is not loaded: its message (naming the
// file, the symbol or both versions, and every folder searched) goes to load_problems(), as does a folder of
// plugin_paths or $C3REG_PLUGIN_PATH that does not exist; the other libraries load. Two components of one kind and
// name are an Error naming both files.
void load_plugins(Registry* registry, const std::vector<std::string>& extra_dirs);
// Loads one library (for tests of the loader); Error naming the file when it cannot.
void load_plugin_library(Registry* registry, const std::string& path);
// Why `path` cannot be a shared library for this machine ("" when its ELF header and the extents it declares fit
// the file): a truncated or foreign file is refused here, as mapping it would end the process with SIGBUS.
std::string shared_library_problem(const std::string& path);
// The default folder: <libdir>/c3reg/plugins beside an installed libc3reg_core.so, else the build tree's plugin
// folder. For messages and `c3reg plugins`.
std::vector<std::string> default_plugin_dirs();

}  // namespace c3reg

// Defines the entry point of a plugin library. `body` is a function `void (c3reg::Registry&)` that adds the
// library's components; an exception it throws becomes the error message, never crosses the C boundary.
#define C3REG_DEFINE_PLUGIN(plugin_name_literal, register_function)                                         \
  extern "C" {                                                                                              \
  static int c3reg_register_trampoline(c3reg::Registry* registry, char* error, std::size_t error_size) {   \
    try {                                                                                                   \
      register_function(*registry);                                                                         \
      return 0;                                                                                             \
    } catch (const std::exception& e) {                                                                     \
      std::snprintf(error, error_size, "%s", e.what());                                                    \
      return 1;                                                                                             \
    } catch (...) {                                                                                         \
      std::snprintf(error, error_size, "unknown exception");                                               \
      return 1;                                                                                             \
    }                                                                                                       \
  }                                                                                                         \
  __attribute__((visibility("default"))) const c3reg_plugin_descriptor* c3reg_plugin_entry() {             \
    static const c3reg_plugin_descriptor descriptor = {                                                     \
        sizeof(c3reg_plugin_descriptor), C3REG_PLUGIN_ABI_VERSION, C3REG_PLUGIN_API_VERSION,                \
        C3REG_BUILD_SIGNATURE,           plugin_name_literal,      &c3reg_register_trampoline};             \
    return &descriptor;                                                                                     \
  }                                                                                                         \
  }
