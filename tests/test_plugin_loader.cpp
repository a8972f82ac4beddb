// The plugin loader refuses broken libraries with messages that name the file and what is wrong.
#include <catch2/catch.hpp>
#include <cstdlib>

#include "c3reg/error.h"
#include "c3reg/conformance.h"
#include "c3reg/plugin.h"

using Catch::Matchers::Contains;

namespace {
const std::string kTestPlugins = std::string(C3REG_BINARY_DIR) + "/test_plugins";
}

TEST_CASE("the bundled plugins load and each kind has its first components") {
  c3reg::Registry registry;
  c3reg::load_plugins(&registry, {});
  CHECK(registry.find(c3reg::ComponentKind::Camera, "omni"));
  CHECK(registry.find(c3reg::ComponentKind::Camera, "pinhole"));
  CHECK(registry.find(c3reg::ComponentKind::Renderer, "embree"));
  CHECK(registry.find(c3reg::ComponentKind::DepthEstimator, "files"));
  CHECK(registry.find(c3reg::ComponentKind::Loss, "edge_product"));
  CHECK(registry.find(c3reg::ComponentKind::Loss, "edge_ncc"));
  CHECK(registry.find(c3reg::ComponentKind::Optimizer, "cmaes"));
}

TEST_CASE("every registered component conforms: documented, defaults valid, can be made, passes its kind's checks") {
  c3reg::Registry registry;
  c3reg::load_plugins(&registry, {});
  int checked = 0;
  for (auto kind : {c3reg::ComponentKind::Camera, c3reg::ComponentKind::Renderer, c3reg::ComponentKind::DepthEstimator,
                    c3reg::ComponentKind::Loss, c3reg::ComponentKind::Optimizer}) {
    for (const auto* info : registry.list(kind)) {
      const std::vector<std::string> problems = c3reg::conformance::check_component(*info);
      for (const auto& p : problems) FAIL_CHECK(p);
      ++checked;
    }
  }
  CHECK(checked >= 7);
}

TEST_CASE("a plugin built for another ABI is refused with the file and both versions") {
  c3reg::Registry registry;
  const std::string lib = kTestPlugins + "/wrong_abi/libc3reg_wrong_abi.so";
  CHECK_THROWS_WITH(c3reg::load_plugin_library(&registry, lib), Contains(lib));
  // wrong_abi.cpp declares this c3reg's ABI version + 41.
  CHECK_THROWS_WITH(c3reg::load_plugin_library(&registry, lib),
                    Contains("ABI version " + std::to_string(C3REG_PLUGIN_ABI_VERSION + 41)));
  CHECK_THROWS_WITH(c3reg::load_plugin_library(&registry, lib),
                    Contains("ABI version " + std::to_string(C3REG_PLUGIN_ABI_VERSION) + ";"));
  CHECK_THROWS_WITH(c3reg::load_plugin_library(&registry, lib), Contains("rebuild"));
}

TEST_CASE("a library without the entry point is refused, naming the symbol and the folders searched") {
  c3reg::Registry registry;
  CHECK_THROWS_WITH(c3reg::load_plugins(&registry, {kTestPlugins + "/no_entry"}), Contains("c3reg_plugin_entry"));
  CHECK_THROWS_WITH(c3reg::load_plugins(&registry, {kTestPlugins + "/no_entry"}), Contains("libc3reg_no_entry.so"));
  CHECK_THROWS_WITH(c3reg::load_plugins(&registry, {kTestPlugins + "/no_entry"}), Contains("folders searched"));
}

TEST_CASE("two plugins with the same kind and name are an error naming both files") {
  c3reg::Registry registry;
  try {
    c3reg::load_plugins(&registry, {kTestPlugins + "/duplicates"});
    FAIL("duplicates were accepted");
  } catch (const c3reg::Error& e) {
    CHECK_THAT(e.what(), Contains("libc3reg_dup_a.so"));
    CHECK_THAT(e.what(), Contains("libc3reg_dup_b.so"));
    CHECK_THAT(e.what(), Contains("duplicate_loss"));
  }
}

TEST_CASE("extra folders come from plugin_paths and from C3REG_PLUGIN_PATH") {
  {
    c3reg::Registry registry;
    c3reg::load_plugins(&registry, {kTestPlugins + "/good"});
    CHECK(registry.find(c3reg::ComponentKind::Loss, "test_extra_loss"));
  }
  {
    setenv("C3REG_PLUGIN_PATH", (kTestPlugins + "/missing:" + kTestPlugins + "/good").c_str(), 1);
    c3reg::Registry registry;
    c3reg::load_plugins(&registry, {});
    unsetenv("C3REG_PLUGIN_PATH");
    CHECK(registry.find(c3reg::ComponentKind::Loss, "test_extra_loss"));
  }
}

TEST_CASE("an unknown component names the nearest one and what is loaded") {
  c3reg::Registry registry;
  c3reg::load_plugins(&registry, {});
  CHECK_THROWS_WITH(registry.require(c3reg::ComponentKind::Optimizer, "cmaesx"), Contains("did you mean 'cmaes'"));
}
