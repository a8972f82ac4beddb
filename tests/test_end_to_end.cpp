// The whole path through the c3reg program on a small synthetic sequence: registration must reduce the error
// against the hidden ground truth, and write a complete, reproducible result.
#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>

#include "test_fixture_sequence.h"

using Catch::Matchers::Contains;

using c3reg_test::output_field;

TEST_CASE("a small registration reduces the error against the hidden ground truth", "[end-to-end]") {
  const std::string seq = c3reg_test::small_sequence_dir();
  REQUIRE(std::filesystem::exists(seq + "/config.yaml"));
  c3reg_test::TempDir out("e2e");
  auto reg = c3reg_test::run_c3reg("register " + seq + "/config.yaml --quiet --out " + out / "result" +
                                   " --set keyframes.K=3 --set optimizer.1.population=24 --set optimizer.1.max_generations=40"
                                   " --set registration.scales=[0.25,0.5,1]");
  INFO(reg.output);
  REQUIRE(reg.exit_code == 0);
  auto eval = c3reg_test::run_c3reg("evaluate " + out / "result/result.yaml --gt " + seq + "/gt.yaml --initial");
  INFO(eval.output);
  REQUIRE(eval.exit_code == 0);
  const double r0 = output_field(eval.output, "initial_rotation_error_deg"), t0 = output_field(eval.output, "initial_translation_error_mm");
  const double r1 = output_field(eval.output, "\nrotation_error_deg"), t1 = output_field(eval.output, "\ntranslation_error_mm");
  CHECK(r0 > 1.0);
  CHECK(t0 > 1.0);
  CHECK(r1 < 0.5 * r0);
  CHECK(t1 < 0.5 * t0);

  YAML::Node result = YAML::LoadFile(out / "result/result.yaml");
  CHECK(result["final_transform"]["matrix_row_major"].size() == 16);
  CHECK(result["seed"].as<int>() == 7);
  CHECK(result["config"]["optimizer"][0]["population"].as<int>() == 24);
  CHECK(result["config"]["keyframes"]["K"].as<int>() == 3);
  CHECK_FALSE(result["machine"].as<std::string>().empty());
  CHECK(result["loss_final"].as<double>() < result["loss_initial"].as<double>());
  CHECK(std::filesystem::exists(out / "result/generations.csv"));
  CHECK(std::filesystem::exists(out / "result/overlays"));
}

TEST_CASE("a result folder that exists is not replaced without --overwrite", "[end-to-end]") {
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir out("exists");
  std::filesystem::create_directories(out / "result");
  c3reg_test::write_file(out / "result/keep.txt", "earlier work");
  auto reg = c3reg_test::run_c3reg("register " + seq + "/config.yaml --quiet --out " + out / "result");
  CHECK(reg.exit_code != 0);
  CHECK_THAT(reg.output, Contains("already exists"));
  CHECK(std::filesystem::exists(out / "result/keep.txt"));
}
