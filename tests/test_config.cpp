// Config validation: unknown keys with a suggestion and line, wrong types and ranges, unknown plugins, --set.
#include <catch2/catch.hpp>

#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/params.h"
#include "c3reg/plugin.h"
#include "c3reg/run_config.h"
#include "test_helpers.h"

using c3reg::Config;
using c3reg::ParamSpec;
using Catch::Matchers::Contains;

namespace {
const std::vector<ParamSpec> kSpecs = {ParamSpec::Int("population", 100, 4, 100000, "population size"),
                                       ParamSpec::Double("sigma0", 0.1, 1e-9, 2, "unit box", "initial step"),
                                       ParamSpec::Choice("mode", "a", {"a", "b"}, "a choice"),
                                       ParamSpec::DoubleList("bounds", "[1, 2, 3]", 3, "mm", "three numbers")};

std::string error_of(const Config& config, const std::string& section) {
  try {
    c3reg::resolve_params(config, section, config.root()[section], kSpecs);
  } catch (const c3reg::Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("defaults fill in what a section leaves out") {
  Config c = Config::from_string("optimizer:\n  population: 50\n", "run.yaml");
  c3reg::Params p = c3reg::resolve_params(c, "optimizer", c.root()["optimizer"], kSpecs);
  CHECK(p.get_int("population") == 50);
  CHECK(p.get_double("sigma0") == Approx(0.1));
  CHECK(p.get_doubles("bounds") == std::vector<double>{1, 2, 3});
}

TEST_CASE("an unknown key names the file, the line, the key and the nearest valid name") {
  Config c = Config::from_string("seed: 3\noptimizer:\n  sigma0: 0.2\n  populaton: 50\n", "run.yaml");
  std::string e = error_of(c, "optimizer");
  CHECK_THAT(e, Contains("run.yaml:4"));
  CHECK_THAT(e, Contains("populaton"));
  CHECK_THAT(e, Contains("did you mean 'population'"));
}

TEST_CASE("a wrong type or an out-of-range value names the file, line and allowed range") {
  CHECK_THAT(error_of(Config::from_string("o:\n  population: many\n", "a.yaml"), "o"), Contains("a.yaml:2"));
  CHECK_THAT(error_of(Config::from_string("o:\n  population: many\n", "a.yaml"), "o"), Contains("whole number"));
  std::string range = error_of(Config::from_string("o:\n\n  sigma0: -1\n", "b.yaml"), "o");
  CHECK_THAT(range, Contains("b.yaml:3"));
  CHECK_THAT(range, Contains("[1e-09, 2]"));
  CHECK_THAT(error_of(Config::from_string("o:\n  mode: c\n", "c.yaml"), "o"), Contains("one of {a, b}"));
  CHECK_THAT(error_of(Config::from_string("o:\n  bounds: [1, 2]\n", "d.yaml"), "o"), Contains("a list of 3 numbers"));
  CHECK_THAT(error_of(Config::from_string("o:\n  population: [1, 2]\n", "e.yaml"), "o"), Contains("e.yaml:2"));
}

TEST_CASE("a --set override changes a value and is checked the same way, naming itself") {
  Config c = Config::from_string("o:\n  population: 50\n", "run.yaml");
  c.apply_override("o.population=60");
  CHECK(c3reg::resolve_params(c, "o", c.root()["o"], kSpecs).get_int("population") == 60);
  c.apply_override("o.population=2");
  CHECK_THAT(error_of(c, "o"), Contains("--set o.population=2"));
  CHECK_THROWS_WITH(c.apply_override("o.population"), Contains("KEY=VALUE"));
  // A component given by name is promoted to a mapping so its parameters can be set.
  Config d = Config::from_string("loss: edge_ncc\n", "run.yaml");
  d.apply_override("loss.weight=2");
  CHECK(d.root()["loss"]["plugin"].as<std::string>() == "edge_ncc");
  CHECK(d.root()["loss"]["weight"].as<double>() == 2);
}

TEST_CASE("YAML syntax errors name the line") {
  CHECK_THROWS_WITH(Config::from_string("a: [1, 2\nb: 3\n", "bad.yaml"), Contains("bad.yaml:"));
}

TEST_CASE("the whole run config is checked: unknown sections and unknown plugins") {
  c3reg::Registry registry;
  c3reg::load_plugins(&registry, {});
  Config misspelt = Config::from_string("keyframe:\n  K: 3\n", "run.yaml");
  CHECK_THROWS_WITH(c3reg::resolve_run_config(misspelt, registry), Contains("did you mean 'keyframes'"));
  Config unknown = Config::from_string("loss: edge_prodcut\n", "run.yaml");
  CHECK_THROWS_WITH(c3reg::resolve_run_config(unknown, registry), Contains("run.yaml:1"));
  CHECK_THROWS_WITH(c3reg::resolve_run_config(unknown, registry), Contains("did you mean 'edge_product'"));
  Config ok = Config::from_string("keyframes:\n  K: 3\noptimizer:\n  plugin: cmaes\n  population: 20\n", "run.yaml");
  c3reg::RunConfig run = c3reg::resolve_run_config(ok, registry);
  CHECK(run.keyframes.K == 3);
  REQUIRE(run.optimizer_stages.size() == run.registration.scales.size());
  for (const auto& stage : run.optimizer_stages) CHECK(stage.params.get_int("population") == 20);
  CHECK(run.optimizer_stages[0].params.get_int("seed") == run.seed);  // the run's seed reaches the optimizer
  // The stages differ in what the schedule sets (stage_schedule.h), so the resolved config lists each.
  const YAML::Node resolved_optimizer = c3reg::resolved_config_yaml(run)["optimizer"];
  REQUIRE(resolved_optimizer.size() == run.optimizer_stages.size());
  for (const auto& stage : resolved_optimizer) CHECK(stage["population"].as<int>() == 20);
  CHECK(resolved_optimizer[1]["sigma0"].as<double>() == 0.3);
}

TEST_CASE("optimizer may be a list with one stage per scale, and the counts must agree") {
  c3reg::Registry registry;
  c3reg::load_plugins(&registry, {});
  Config two = Config::from_string(
      "registration:\n  scales: [0.125, 0.25]\noptimizer:\n  - {plugin: cmaes, population: 50}\n"
      "  - {plugin: cmaes, population: 12, sigma0: 0.3}\n", "run.yaml");
  c3reg::RunConfig run = c3reg::resolve_run_config(two, registry);
  REQUIRE(run.optimizer_stages.size() == 2);
  CHECK(run.optimizer_stages[0].params.get_int("population") == 50);
  CHECK(run.optimizer_stages[1].params.get_int("population") == 12);
  CHECK(c3reg::resolved_config_yaml(run)["optimizer"].size() == 2);
  two.apply_override("optimizer.2.population=30");
  CHECK(c3reg::resolve_run_config(two, registry).optimizer_stages[1].params.get_int("population") == 30);
  CHECK_THROWS_WITH(two.apply_override("optimizer.3.population=30"), Contains("stage number from 1 to 2"));
  Config mismatch = Config::from_string("registration:\n  scales: [0.125]\noptimizer: [cmaes, cmaes]\n", "run.yaml");
  CHECK_THROWS_WITH(c3reg::resolve_run_config(mismatch, registry), Contains("one optimizer per scale"));
  Config typo = Config::from_string("registration:\n  scales: [0.1, 0.2]\noptimizer:\n  - cmaes\n  - {plugin: cmaes, populaton: 3}\n",
                                    "run.yaml");
  CHECK_THROWS_WITH(c3reg::resolve_run_config(typo, registry), Contains("run.yaml:5"));
}

TEST_CASE("nearest_name suggests only plausible typos") {
  CHECK(c3reg::nearest_name("sigam0", {"sigma0", "population"}) == "sigma0");
  CHECK(c3reg::nearest_name("zzzzzz", {"sigma0", "population"}).empty());
}

TEST_CASE("the shipped configs validate: the registration template and the camera block") {
  c3reg::Registry registry;
  c3reg::load_plugins(&registry, {});
  const std::string dir = std::string(C3REG_SOURCE_DIR) + "/configs";
  c3reg::RunConfig run = c3reg::resolve_run_config(Config::load(dir + "/templates/register.yaml", {}), registry);
  CHECK(run.optimizer_stages.size() == 3);
  CHECK(run.camera.params.get_int("width_px") == 1350);
  Config camera = Config::load(dir + "/cameras/olympus_cf_hq190l.yaml", {});
  YAML::Node wrapped(YAML::NodeType::Map);
  wrapped["camera"] = camera.root();
  Config as_section = Config::from_string(YAML::Dump(wrapped), "olympus_cf_hq190l.yaml");
  CHECK(c3reg::resolve_run_config(as_section, registry).camera.params.get_double("a3") == Approx(6.25674244578925e-7));
}

TEST_CASE("plugin_paths that are not a list of folders name the config's line") {
  // Found by fuzz_config: a scalar is read as a flow list, and yaml-cpp's parse error of it escaped as the whole
  // message, without the file.
  for (const char* text : {"plugin_paths: a, [b\n", "plugin_paths: [a, [b]]\n"}) {
    INFO(text);
    const c3reg::Config c = c3reg::Config::from_string(text, "run.yaml");
    CHECK_THAT(c3reg_test::error_of([&] { c3reg::config_plugin_paths(c); }),
               Contains("run.yaml:1") && Contains("plugin_paths"));
  }
}

namespace {

// A value of the spec's type that its range refuses (a typed value where one exists, as `threads: -1` is), or one
// of another type; "" for a free string.
std::string refused_value(const ParamSpec& spec) {
  switch (spec.type) {
    case c3reg::ParamType::Int:
      return spec.min > -1e15 ? std::to_string(static_cast<long>(spec.min) - 1) : "many";
    case c3reg::ParamType::Double: return spec.min > -1e299 ? c3reg::number_text(spec.min - 1 - std::abs(spec.min), 17) : "many";
    case c3reg::ParamType::Bool: return "maybe";
    case c3reg::ParamType::Choice: return "no_such_choice";
    case c3reg::ParamType::DoubleList: return "[1, x]";
    case c3reg::ParamType::String: return spec.name == "rgb_pattern" ? "\"%s.png\"" : "";
  }
  return "";
}

// The error of a config file whose line `line` (1-based) sets `key` of `section` to `value` and is otherwise valid.
std::string file_error(const std::string& section, const std::string& plugin, const std::string& key,
                       const std::string& value, int* line) {
  std::string yaml = "# every other setting is a default\nseed: 3\n";
  int at = 3;
  if (section != "sequence") {
    yaml += "sequence:\n  mesh: m.obj\n";
    at += 2;
  }
  if (section.empty()) {
    yaml += key + ": " + value + "\n";
  } else {
    yaml += section + ":\n";
    ++at;
    if (!plugin.empty()) {
      yaml += "  plugin: " + plugin + "\n";
      ++at;
    }
    if (section == "sequence" && key != "mesh") {
      yaml += "  mesh: m.obj\n";
      ++at;
    }
    yaml += "  " + key + ": " + value + "\n";
  }
  *line = at;
  return c3reg_test::error_of([&] {
    c3reg::resolve_run_config(Config::from_string(yaml, "seq.yaml", "."), c3reg_test::test_registry());
  });
}

}  // namespace

TEST_CASE("every key of a config file, set to a value it refuses, is blamed on its own line and by its name",
          "[config][bad_input]") {
  // `--set threads=-1` was once blamed on line 1 of the config file; the file's own keys must name their line.
  struct Key {
    std::string section, plugin;
    ParamSpec spec;
  };
  std::vector<Key> keys = {{"", "", ParamSpec::Int("seed", 1, 0, 2147483647, "")},
                           {"", "", ParamSpec::Int("threads", 0, 0, 1024, "")}};
  for (const auto& section : c3reg::framework_sections())
    for (const auto& spec : section.params) keys.push_back({section.name, "", spec});
  for (c3reg::ComponentKind kind : {c3reg::ComponentKind::Camera, c3reg::ComponentKind::Renderer,
                                    c3reg::ComponentKind::DepthEstimator, c3reg::ComponentKind::Loss,
                                    c3reg::ComponentKind::Optimizer})
    for (const c3reg::ComponentInfo* info : c3reg_test::test_registry().list(kind))
      for (const auto& spec : info->params) keys.push_back({c3reg::kind_name(kind), info->name, spec});
  int checked = 0;
  for (const Key& k : keys) {
    const std::string value = refused_value(k.spec);
    if (value.empty()) continue;
    int line = 0;
    const std::string e = file_error(k.section, k.plugin, k.spec.name, value, &line);
    INFO((k.section.empty() ? "" : k.section + ".") << k.spec.name << " = " << value << " (" << k.plugin << ")");
    CHECK_THAT(e, Contains("seq.yaml:" + std::to_string(line) + ": ") && Contains(k.spec.name));
    ++checked;
  }
  CHECK(checked > 100);
}

TEST_CASE("the run's threads reach the renderer as its own parameter, unless its section sets one") {
  c3reg::Registry& registry = c3reg_test::test_registry();
  c3reg::RunConfig run = c3reg::resolve_run_config(Config::from_string("threads: 1\n", "run.yaml"), registry);
  CHECK(run.renderer.params.get_int("threads") == 1);
  run = c3reg::resolve_run_config(Config::from_string("threads: 1\nrenderer: {plugin: embree, threads: 2}\n", "run.yaml"),
                                  registry);
  CHECK(run.renderer.params.get_int("threads") == 2);
  run = c3reg::resolve_run_config(Config::from_string("loss: edge_product\n", "run.yaml"), registry);
  CHECK(run.renderer.params.get_int("threads") == 0);  // every core, OpenMP's default
}

TEST_CASE("a plugin changed by --set drops the file's keys the new plugin does not have, and keeps the rest",
          "[config]") {
  c3reg::Registry& registry = c3reg_test::test_registry();
  // A config written for the files estimator, switched to onnx on the command line: `folder` was the old plugin's.
  Config c = Config::from_string("depth_estimator:\n  plugin: files\n  folder: depth\n", "run.yaml");
  c.apply_override("depth_estimator.plugin=onnx");
  c.apply_override("depth_estimator.input_width_px=160");
  const c3reg::RunConfig run = c3reg::resolve_run_config(c, registry);
  CHECK(run.depth_estimator.name == "onnx");
  CHECK(run.depth_estimator.params.get_int("input_width_px") == 160);
  CHECK_FALSE(c3reg::resolved_config_yaml(run)["depth_estimator"]["folder"]);
  // A key the new plugin shares stays: an omni camera's size carries over to a pinhole, its polynomial does not.
  Config cam = Config::from_string("camera:\n  plugin: omni\n  width_px: 200\n  height_px: 160\n  a0: 300\n", "run.yaml");
  cam.apply_override("camera.plugin=pinhole");
  const c3reg::RunConfig pinhole = c3reg::resolve_run_config(cam, registry);
  CHECK(pinhole.camera.params.get_int("width_px") == 200);
  CHECK(pinhole.camera.params.get_int("height_px") == 160);
  CHECK_FALSE(c3reg::resolved_config_yaml(pinhole)["camera"]["a0"]);
  // A wrong key given on the command line is still refused, naming the --set.
  Config wrong = Config::from_string("depth_estimator:\n  plugin: files\n  folder: depth\n", "run.yaml");
  wrong.apply_override("depth_estimator.plugin=onnx");
  wrong.apply_override("depth_estimator.folder=x");
  CHECK_THROWS_WITH(c3reg::resolve_run_config(wrong, registry), Contains("--set depth_estimator.folder=x"));
  // Without a plugin change nothing is dropped: the file's unknown key is the file's mistake.
  Config same = Config::from_string("depth_estimator:\n  plugin: files\n  folderr: depth\n", "run.yaml");
  CHECK_THROWS_WITH(c3reg::resolve_run_config(same, registry), Contains("run.yaml:3"));
}
