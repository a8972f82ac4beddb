// The Catch2 test runner (Catch2 2.x provides main).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
