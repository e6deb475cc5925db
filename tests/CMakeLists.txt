find_package(GTest REQUIRED)
include(GoogleTest)

# Core library tests: one executable, one file per module.
add_executable(quadlab_core_tests
  test_model.cpp
  test_box_qp.cpp
  test_lqr.cpp
  test_tvlqr.cpp
  test_ilqr.cpp
  test_scenarios.cpp
  test_mpc.cpp
  test_sweep.cpp
  test_compare.cpp
  test_policy.cpp
  test_riccati_kernels.cpp
)
target_link_libraries(quadlab_core_tests PRIVATE quadlab::core GTest::gtest_main)
gtest_discover_tests(quadlab_core_tests DISCOVERY_TIMEOUT 60)

# Replaces the global operator new to count allocations, so it stands alone.
add_executable(quadlab_alloc_tests test_ilqr_alloc.cpp)
target_link_libraries(quadlab_alloc_tests PRIVATE quadlab::core GTest::gtest_main)
gtest_discover_tests(quadlab_alloc_tests DISCOVERY_TIMEOUT 60)

if(QUADLAB_BUILD_SERVER)
  add_subdirectory(session)
  add_subdirectory(sweep)
  add_subdirectory(api)
  # Dependencies point one way (README, "Code"): no layer includes a layer above it.
  # A one-node Slurm cluster runs a 4-shard sweep (scripts/slurm-sweep.sh); skipped without slurm.
  add_test(NAME slurm_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm_sweep.sh $<TARGET_FILE:quadlab>)
  set_tests_properties(slurm_sweep PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 RUN_SERIAL TRUE)
  if(NOT QUADLAB_SANITIZE)  # sanitizers bring their own allocator: its RSS says nothing of glibc's
    # The server gives back the memory of its biggest answers (issue 7, item 10).
    add_test(NAME response_memory COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/load/response_memory.py $<TARGET_FILE:quadlab>)
    set_tests_properties(response_memory PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
  endif()
  # The README's console examples, run against this build and compared (issue 29; masks named in
  # the script). They print full doubles from an x86-64-v3 build, whose last digits another
  # instruction set may change, so other builds (sanitized ones are baseline) do not run them.
  if(QUADLAB_MARCH STREQUAL "x86-64-v3" AND NOT QUADLAB_SANITIZE)
    add_test(NAME readme_examples COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme/readme_examples.py
             $<TARGET_FILE:quadlab> ${PROJECT_SOURCE_DIR}/README.md)
    set_tests_properties(readme_examples PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)  # live sessions' timing
  endif()
  add_test(NAME server_layers COMMAND ${CMAKE_COMMAND} -DSERVER=${PROJECT_SOURCE_DIR}/server
           -DINCLUDE=${PROJECT_SOURCE_DIR}/include -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.cmake)
endif()
if(QUADLAB_FUZZ AND QUADLAB_BUILD_SERVER)  # -DQUADLAB_FUZZ=ON: libFuzzer targets (clang, scripts/fuzz.sh)
  add_subdirectory(fuzz)
endif()
