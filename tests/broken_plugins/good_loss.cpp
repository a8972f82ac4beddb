// A well-formed extra plugin in its own folder, loaded through plugin_paths / C3REG_PLUGIN_PATH in the tests.
#include <cstdio>

#include "c3reg/plugin.h"
#include "test_loss_component.h"

namespace {
void register_all(c3reg::Registry& r) { c3reg_test::register_trivial_loss(r, "test_extra_loss"); }
}  // namespace
C3REG_DEFINE_PLUGIN(C3REG_TEST_PLUGIN_NAME, register_all)
