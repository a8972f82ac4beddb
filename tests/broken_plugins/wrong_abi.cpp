// A plugin that claims another ABI version: the loader must refuse it before calling into it.
#include <cstdio>

#include "c3reg/plugin.h"

namespace {
int never_called(c3reg::Registry*, char* error, std::size_t size) {
  std::snprintf(error, size, "register_components of a wrong-ABI plugin was called");
  return 1;
}
}  // namespace

extern "C" __attribute__((visibility("default"))) const c3reg_plugin_descriptor* c3reg_plugin_entry() {
  static const c3reg_plugin_descriptor d = {sizeof(c3reg_plugin_descriptor), C3REG_PLUGIN_ABI_VERSION + 41,
                                            C3REG_PLUGIN_API_VERSION, C3REG_BUILD_SIGNATURE, "wrong_abi",
                                            &never_called};
  return &d;
}
