// The one Catch2 main for iapf_tests; every tests/test_*.cpp only defines TEST_CASEs.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
