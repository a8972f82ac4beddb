// Registering the small fixture sequence with a given optimizer schedule, for the tests that compare stage lists.
#pragma once

#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>
#include <string>

#include "test_fixture_sequence.h"

namespace c3reg_test {

// `c3reg register` of the small sequence into OUT/NAME with registration.scales and optimizer set as given (YAML
// text); REQUIREs success and returns its result.yaml. The loss is the paper's edge product, which these stage
// comparisons were measured with (synth sequence now writes depth_gc, whose ceres stage on this fixture walks to a
// face of its box and is recentred twice).
inline YAML::Node register_small_sequence(const std::string& out, const std::string& name, const std::string& scales,
                                          const std::string& optimizer) {
  const auto r = run_c3reg("register " + small_sequence_dir() + "/config.yaml --out " + out + "/" + name + " --quiet" +
                           " --set loss=edge_product --set 'registration.scales=" + scales + "'" +
                           " --set 'optimizer=" + optimizer + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  return YAML::LoadFile(out + "/" + name + "/result.yaml");
}

}  // namespace c3reg_test
