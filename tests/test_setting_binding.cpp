// Settings declared once (setting_binding.h): the schema's defaults are the structs' own, and each key fills its
// own member.
#include <catch2/catch.hpp>

#include "c3reg/config.h"
#include "c3reg/run_config.h"
#include "c3reg/setting_binding.h"
#include "test_helpers.h"

using c3reg::Config;

namespace {

struct Toy {
  double width_mm = 2.5;
  int count = 7;
  bool on = true;
  std::string mode = "b";
  std::vector<double> list;
};

const c3reg::SettingBindings<Toy>& toy_bindings() {
  static const c3reg::SettingBindings<Toy> b = {
      c3reg::bind_double(&Toy::width_mm, "width_mm", 0, 10, "mm", "a width"),
      c3reg::bind_int(&Toy::count, "count", 1, 100, "a count"),
      c3reg::bind_bool(&Toy::on, "on", "a switch"),
      c3reg::bind_choice(&Toy::mode, "mode", {"a", "b"}, "a choice"),
      c3reg::bind_doubles(&Toy::list, "list", "[1, 2]", -1, "", "a list"),
  };
  return b;
}

// The default a section's schema gives for `key`, as config text.
std::string schema_default(const std::string& section, const std::string& key) {
  for (const auto& s : c3reg::framework_sections())
    if (s.name == section)
      for (const auto& p : s.params)
        if (p.name == key) return p.default_value;
  FAIL("no key " << section << "." << key);
  return "";
}

}  // namespace

TEST_CASE("a binding's spec takes the struct's default, and filling writes each member in its own type") {
  const std::vector<c3reg::ParamSpec> specs = c3reg::binding_specs(toy_bindings());
  REQUIRE(specs.size() == 5);
  CHECK(std::stod(specs[0].default_value) == 2.5);
  CHECK(specs[1].default_value == "7");
  CHECK(specs[3].default_value == "b");

  Config c = Config::from_string("toy:\n  width_mm: 4.25\n  on: false\n  list: [3, 4, 5]\n", "toy.yaml");
  const c3reg::Params p = c3reg::resolve_params(c, "toy", c.root()["toy"], specs);
  Toy t;
  t.count = -1;  // not in the config: filled with the default again
  c3reg::fill_settings(p, toy_bindings(), &t);
  CHECK(t.width_mm == 4.25);
  CHECK(t.count == 7);
  CHECK(!t.on);
  CHECK(t.mode == "b");
  CHECK(t.list == std::vector<double>{3, 4, 5});
}

TEST_CASE("the framework's sections give the documented defaults, in the schema and in code alike") {
  // edges.sigma_px was 2.0 in EdgeSettings and 3.0 in the schema: a struct built in code blurred less than a run.
  // The values are README's and the template's (configs/templates/register.yaml).
  CHECK(c3reg::EdgeSettings{}.sigma_px == 3.0);
  CHECK(schema_default("edges", "sigma_px") == "3");
  CHECK(c3reg::QualitySettings{}.edge_error_px == 0);  // 0: the loss's own calibrated value
  CHECK(schema_default("quality", "edge_error_px") == "0");
  CHECK(c3reg::KeyframeSettings{}.K == 5);
  CHECK(schema_default("keyframes", "K") == "5");
  CHECK(schema_default("registration", "pivot") == "cameras");

  const c3reg::RunConfig run =
      c3reg::resolve_run_config(Config::from_string("loss: edge_product\n", "run.yaml"), c3reg_test::test_registry());
  CHECK(run.edges.sigma_px == c3reg::EdgeSettings{}.sigma_px);
  CHECK(run.edges.border_erosion_px == c3reg::EdgeSettings{}.border_erosion_px);
  CHECK(run.registration.stage_shrink == c3reg::RegistrationSettings{}.stage_shrink);
  CHECK(run.quality.min_stage_image_px == c3reg::QualitySettings{}.min_stage_image_px);
}

TEST_CASE("every key of the keyframes, edges, registration and quality sections fills its own member") {
  // Each value differs from its default and from the others of its type, so a binding to the wrong member shows.
  const std::string yaml = R"(keyframes: {K: 4, interval: 9, first: 2, select: edges, candidates_per_window: 6}
edges: {sigma_px: 1.5, canny_low: 0.03, canny_high: 0.2, aperture: 5, log_depth: false, max_depth_mm: 80,
        border_erosion_px: 3, intensity_canny_low: 0.25, intensity_canny_high: 0.6}
quality: {uncertainty: false, uncertainty_tiles: 3, uncertainty_step: 0.4, edge_error_px: 0.35,
          frame_scale: 0.2, frame_stride: 5, max_rotation_3sigma_deg: 0.7, max_translation_3sigma_mm: 0.8,
          min_stage_image_px: 40}
registration: {rotation_bound_rad: 0.07, translation_bound_mm: 5, scales: [0.5, 1], stage_shrink: 0.3,
               simplify_px: 0.6, write_overlays: false, domain: colour, candidates: 3, pivot: seen,
               face_fraction: 0.9, face_recentres: 1, refine: model+time_offset, refine_keyframes: 10,
               refine_scale: 0.45, refine_rotation_bound_rad: 0.02, refine_translation_bound_mm: 2.5,
               refine_time_bound_s: 0.15, refine_min_observable: 0.25}
loss: edge_ncc
)";
  const c3reg::RunConfig run =
      c3reg::resolve_run_config(Config::from_string(yaml, "run.yaml"), c3reg_test::test_registry());
  const auto& k = run.keyframes;
  CHECK((k.K == 4 && k.interval == 9 && k.first == 2 && k.select == "edges" && k.candidates_per_window == 6));
  const auto& e = run.edges;
  CHECK(e.sigma_px == 1.5);
  CHECK(e.canny_low == 0.03);
  CHECK(e.canny_high == 0.2);
  CHECK(e.aperture == 5);
  CHECK(!e.log_depth);
  CHECK(e.max_depth_mm == 80);
  CHECK(e.border_erosion_px == 3);
  CHECK(e.intensity_canny_low == 0.25);
  CHECK(e.intensity_canny_high == 0.6);
  const auto& q = run.quality;
  CHECK((!q.uncertainty && q.uncertainty_tiles == 3 && q.uncertainty_step == 0.4 && q.edge_error_px == 0.35));
  CHECK((q.frame_scores && q.frame_scale == 0.2 && q.frame_stride == 5));  // frame_scores left at its default
  CHECK((q.max_rotation_3sigma_deg == 0.7 && q.max_translation_3sigma_mm == 0.8 && q.min_stage_image_px == 40));
  const auto& r = run.registration;
  CHECK((r.rotation_bound_rad == 0.07 && r.translation_bound_mm == 5));
  CHECK(r.scales == std::vector<double>{0.5, 1});
  CHECK((r.stage_shrink == 0.3 && r.simplify_px == 0.6 && !r.write_overlays && r.domain == "colour"));
  CHECK((r.candidates == 3 && r.pivot == "seen" && r.face_fraction == 0.9 && r.face_recentres == 1));
  CHECK((r.refine == "model+time_offset" && r.refine_keyframes == 10 && r.refine_scale == 0.45));
  CHECK((r.refine_rotation_bound_rad == 0.02 && r.refine_translation_bound_mm == 2.5));
  CHECK((r.refine_time_bound_s == 0.15 && r.refine_min_observable == 0.25));
}
