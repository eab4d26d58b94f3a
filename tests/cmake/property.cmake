# property.* tests (label "property"): seeded randomized property tests of Controller::step(),
# tests/property/property_tests.cpp, one ctest case per TEST_CASE. include()d from
# tests/CMakeLists.txt. Seed and size from the environment:
#   IAPF_PROPERTY_SEED=N IAPF_PROPERTY_COUNT=M ctest -L property
# The default count (2000 configurations x 8 inputs per algorithm and scalar type) makes 256000
# step() calls in a second or two. A long run (1e7 random inputs, 2e7 step() calls):
#   IAPF_PROPERTY_COUNT=156250 ./iapf_property_tests
iapf_watch_file(_iapf_has_property "${PROJECT_SOURCE_DIR}/tests/property/property_tests.cpp")
if(NOT _iapf_has_property)
  return()
endif()
add_executable(iapf_property_tests "${PROJECT_SOURCE_DIR}/tests/property/property_tests.cpp")
target_link_libraries(iapf_property_tests PRIVATE iapf::iapf Catch2::Catch2)
iapf_configure_test_program(iapf_property_tests)
catch_discover_tests(iapf_property_tests
  TEST_PREFIX "property."
  EXTRA_ARGS --warn NoTests
  PROPERTIES LABELS property TIMEOUT 300)
