// Built twice (two libraries) registering the same loss name: the loader must name both files.
#include <cstdio>

#include "c3reg/plugin.h"
#include "test_loss_component.h"

namespace {
void register_all(c3reg::Registry& r) { c3reg_test::register_trivial_loss(r, "duplicate_loss"); }
}  // namespace
C3REG_DEFINE_PLUGIN(C3REG_TEST_PLUGIN_NAME, register_all)
