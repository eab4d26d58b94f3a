# no_alloc: a control step and a simulator step allocate nothing after set-up (Eigen's run-time
# malloc check plus a counting global operator new). Its own executable: EIGEN_RUNTIME_NO_MALLOC
# must be defined in every translation unit that includes Eigen, and operator new is global.
add_executable(iapf_no_alloc "${CMAKE_CURRENT_LIST_DIR}/../no_alloc/no_alloc.cpp")
target_link_libraries(iapf_no_alloc PRIVATE iapf::iapf)
iapf_configure_own_target(iapf_no_alloc)
add_test(NAME no_alloc.control_and_simulator_steps COMMAND iapf_no_alloc)
set_tests_properties(no_alloc.control_and_simulator_steps PROPERTIES TIMEOUT 120)
