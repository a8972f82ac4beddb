// The plugin loader refuses broken libraries with messages that name the file and what is wrong.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "c3reg/error.h"
#include "c3reg/conformance.h"
#include "c3reg/plugin.h"
#include "test_fixture_sequence.h"
#include "test_helpers.h"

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

namespace {
// Every component the bundled plugins make, by kind (the names configs use). A plugin that stops registering one, or
// a new one not listed here, fails the tests below.
const std::map<std::string, std::set<std::string>> kBundledComponents = {
    {"camera", {"omni", "pinhole"}},
    {"renderer", {"embree", "raster"}},
    {"depth_estimator", {"files", "onnx"}},
    {"loss", {"depth_gc", "depth_l1", "depth_l2", "depth_ncc", "edge_dice", "edge_l1", "edge_l2", "edge_ncc", "edge_product"}},
    {"optimizer", {"ceres", "cmaes", "nlopt"}},
};
std::size_t bundled_component_count() {
  std::size_t n = 0;
  for (const auto& [kind, names] : kBundledComponents) n += names.size();
  return n;
}
}  // namespace

TEST_CASE("c3reg plugins lists every bundled component: one library per plugins/ folder") {
  const c3reg_test::RunResult listed = c3reg_test::run_c3reg("plugins --check");
  INFO(listed.output);
  REQUIRE(listed.exit_code == 0);
  // "ok    KIND NAME  (LIBRARY)", one line per component that loaded and conforms.
  std::map<std::string, std::set<std::string>> found;
  std::set<std::string> libraries;
  const std::regex line("ok +([a-z_]+) ([a-z0-9_]+)  \\((.*)\\)");
  std::istringstream lines(listed.output);
  for (std::string l; std::getline(lines, l);) {
    std::smatch m;
    if (!std::regex_match(l, m, line)) continue;
    found[m[1]].insert(m[2]);
    libraries.insert(std::filesystem::path(m[3].str()).filename().string());
  }
  CHECK(found == kBundledComponents);
  CHECK_THAT(listed.output, Contains(std::to_string(bundled_component_count()) + " components conform, 0 do not"));
  // Each plugins/<kind>/<name>/ folder is the library libc3reg_<name>.so, and it made at least one of them.
  int folders = 0;
  for (const auto& kind_dir : std::filesystem::directory_iterator(std::string(C3REG_SOURCE_DIR) + "/plugins"))
    if (kind_dir.is_directory())
      for (const auto& plugin_dir : std::filesystem::directory_iterator(kind_dir.path()))
        if (std::filesystem::exists(plugin_dir.path() / "CMakeLists.txt")) {
          ++folders;
          const std::string library = "libc3reg_" + plugin_dir.path().filename().string() + ".so";
          INFO(plugin_dir.path());
          CHECK(libraries.count(library) == 1);
        }
  CHECK(folders == static_cast<int>(libraries.size()));
  CHECK(folders == 13);  // the bundled plugin folders: a new one needs its components listed above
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
  CHECK(checked == static_cast<int>(bundled_component_count()));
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
  CHECK_THROWS_WITH(c3reg::load_plugin_library(&registry, kTestPlugins + "/no_entry/libc3reg_no_entry.so"),
                    Contains("c3reg_plugin_entry"));
  // In a plugin folder it is reported, and the other libraries still load.
  c3reg::load_plugins(&registry, {kTestPlugins + "/no_entry"});
  REQUIRE(registry.load_problems().size() == 1);
  CHECK_THAT(registry.load_problems()[0],
             Contains("c3reg_plugin_entry") && Contains("libc3reg_no_entry.so") && Contains("folders searched"));
  CHECK(registry.find(c3reg::ComponentKind::Optimizer, "cmaes"));
  // A config that asks for a component that is not there is told which library could not be loaded.
  CHECK_THROWS_WITH(registry.require(c3reg::ComponentKind::Loss, "from_the_broken_one"),
                    Contains("may be in a library that was not loaded") && Contains("libc3reg_no_entry.so"));
}

TEST_CASE("a truncated or garbage library is refused before dlopen (which would die of SIGBUS), and the rest load") {
  c3reg_test::TempDir dir("plugins");
  const std::string good = kTestPlugins + "/good/libc3reg_good_extra.so";
  std::filesystem::copy_file(good, dir / "libc3reg_good_extra.so");
  std::filesystem::copy_file(good, dir / "libc3reg_truncated.so");
  std::filesystem::resize_file(dir / "libc3reg_truncated.so", 4096);  // headers whole, segments cut off
  c3reg_test::write_file(dir / "libgarbage.so", "not a library at all");
  CHECK_THAT(c3reg::shared_library_problem(dir / "libc3reg_truncated.so"), Contains("truncated"));
  CHECK_THAT(c3reg::shared_library_problem(dir / "libgarbage.so"), Contains("no ELF header"));
  CHECK(c3reg::shared_library_problem(good).empty());

  // In a separate process: before this check, the truncated file ended the program with SIGBUS.
  const auto r = c3reg_test::run_c3reg("plugins --plugin-path " + dir.path());
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("test_extra_loss"));
  CHECK_THAT(r.output, Contains("c3reg: warning: cannot load plugin " + (dir / "libc3reg_truncated.so")));
  CHECK_THAT(r.output, Contains("cannot load plugin " + (dir / "libgarbage.so")));
}

TEST_CASE("a plugin folder that does not exist, or is a file, is reported") {
  c3reg_test::TempDir dir("plugin_path");
  c3reg_test::write_file(dir / "file", "x");
  setenv("C3REG_PLUGIN_PATH", ((dir / "missing") + ":" + (dir / "file")).c_str(), 1);
  c3reg::Registry registry;
  c3reg::load_plugins(&registry, {});
  unsetenv("C3REG_PLUGIN_PATH");
  REQUIRE(registry.load_problems().size() == 2);
  CHECK_THAT(registry.load_problems()[0], Contains("C3REG_PLUGIN_PATH names " + (dir / "missing") + ", which does not exist"));
  CHECK_THAT(registry.load_problems()[1], Contains(dir / "file") && Contains("not a folder"));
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

namespace {
// A registration of the small fixture with a loss from the faulty test plugin, on two threads so that the failing
// call lands inside the parallel scoring of a population (8 candidates x K keyframes).
c3reg_test::RunResult register_with_faulty_loss(const c3reg_test::TempDir& dir, const std::string& loss) {
  return c3reg_test::run_c3reg("register " + c3reg_test::small_sequence_dir() + "/config.yaml --out " + (dir / "out") +
                               " --quiet --plugin-path " + kTestPlugins + "/faulty --set loss=" + loss +
                               " --set loss.fail_on_call=20 --set threads=2 --set 'registration.scales=[0.5]'" +
                               " --set 'optimizer={plugin: cmaes, population: 8, max_generations: 4}'");
}

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}
}  // namespace

TEST_CASE("a loss that throws inside the parallel scoring ends the run with one error naming it, and no result") {
  c3reg_test::TempDir dir("faulty_throw");
  const auto r = register_with_faulty_loss(dir, "throwing_loss");
  INFO(r.output);
  CHECK(r.exit_code == 1);  // an error, not std::terminate's SIGABRT (134 from the shell)
  CHECK_THAT(r.output, Contains("loss 'throwing_loss' failed scoring frame") &&
                           Contains("deliberate failure on call 20"));
  CHECK(count_of(r.output, "error:") == 1);
  CHECK(std::filesystem::is_empty(dir.path()));  // no result and no staging folder left behind
}

TEST_CASE("a loss that returns NaN ends the run with one error naming it, and no result") {
  c3reg_test::TempDir dir("faulty_nan");
  const auto r = register_with_faulty_loss(dir, "nan_loss");
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("loss 'nan_loss' returned NaN scoring frame") &&
                           Contains("a loss's cost must be a finite number"));
  CHECK(count_of(r.output, "error:") == 1);
  CHECK(std::filesystem::is_empty(dir.path()));
}
