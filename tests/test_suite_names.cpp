// The suite's own test names, as ctest runs them: catch_discover_tests makes one ctest test per name and runs it by
// that name, so a name CMake splits (at ';', its list separator) or Catch reads as an option (a leading '-') runs no
// test at all, and ctest calls it passed ("No test cases matched").
#include <catch2/catch.hpp>

#include <string>

TEST_CASE("test names: none holds a semicolon or starts with a dash, so that ctest runs every case by its name", "[suite]") {
  const auto& tests = Catch::getAllTestCasesSorted(*Catch::getCurrentContext().getConfig());
  REQUIRE(tests.size() > 100);
  for (const Catch::TestCase& test : tests) {
    INFO(test.name);
    CHECK(test.name.find(';') == std::string::npos);
    CHECK(test.name.rfind('-', 0) != 0);
  }
}
