# arm.* tests (label "arm"): the core on ARM (scripts/test-arm.sh, docs/embedding.md).
#   arm.aarch64    the core unit tests and the core no-allocation proof cross-built for aarch64
#                  (FCL provably off the include path) and run under qemu-aarch64
#   arm.cortex_m7  a bare-metal Controller<float> on qemu's mps2-an500: no heap in the steps,
#                  code size and stack reported, the host's numbers to float tolerance
# Not part of the README's test command (minutes of cross-compiling and emulation): configure
# with -DIAPF_TEST_ARM=ON, as .ci/run does, or run scripts/test-arm.sh. Exit 77 (skipped) when
# the toolchains cannot be installed.
option(IAPF_TEST_ARM "Add the arm.* tests (ARM cross toolchains and qemu)" OFF)
if(NOT IAPF_TEST_ARM OR IAPF_SANITIZE OR WIN32)
  return()
endif()
find_program(IAPF_BASH bash)
if(NOT IAPF_BASH)
  message(SEND_ERROR "iapf: IAPF_TEST_ARM needs bash")
  return()
endif()
add_test(NAME arm.aarch64
         COMMAND "${IAPF_BASH}" "${PROJECT_SOURCE_DIR}/scripts/test-arm.sh" aarch64)
set_tests_properties(arm.aarch64 PROPERTIES
  ENVIRONMENT "IAPF_ARM_BUILD_DIR=${PROJECT_BINARY_DIR}/arm/aarch64" TIMEOUT 2400)
add_test(NAME arm.cortex_m7
         COMMAND "${IAPF_BASH}" "${PROJECT_SOURCE_DIR}/scripts/test-arm.sh" cortex-m7)
set_tests_properties(arm.cortex_m7 PROPERTIES
  ENVIRONMENT "IAPF_M7_BUILD_DIR=${PROJECT_BINARY_DIR}/arm/cortex-m7" TIMEOUT 900)
set_tests_properties(arm.aarch64 arm.cortex_m7 PROPERTIES
  LABELS arm SKIP_RETURN_CODE 77 RESOURCE_LOCK iapf_apt)  # both may run apt-get
# Start the long ones first (ctest -j runs higher COST first when it has no timing history): the
# aarch64 build and qemu run is ~5 min of one core, which the rest of the suite overlaps.
set_tests_properties(arm.aarch64 PROPERTIES COST 10000)
set_tests_properties(arm.cortex_m7 PROPERTIES COST 5000)
