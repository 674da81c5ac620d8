include(GoogleTest)
# One test program per tests/<area>/ folder, mirroring src/<area>/. Each links only the
# library of its area (and what that library declares), so an undeclared dependency
# between folders fails to link here. cli tests drive the built program (all of it);
# perf checks the allocation-free step loops of plant, control and learn.
set(BIPED_TEST_LIBS_cli biped_all)
set(BIPED_TEST_LIBS_perf biped_learn)
# integration: what several areas must agree on (one meaning of each disturbance).
set(BIPED_TEST_LIBS_integration biped_all)
file(GLOB BIPED_TEST_AREAS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${BIPED_TEST_AREAS})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${area} AND NOT area MATCHES "^(data|bench|fuzz)$")
    file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cc)
    if(srcs)
      if(DEFINED BIPED_TEST_LIBS_${area})
        set(libs ${BIPED_TEST_LIBS_${area}})
      elseif(TARGET biped_${area})
        set(libs biped_${area})
      else()
        message(FATAL_ERROR "tests/${area}/: no library biped_${area}; map it in tests/CMakeLists.txt")
      endif()
      add_executable(test_${area} ${srcs})
      target_link_libraries(test_${area} PRIVATE ${libs} GTest::gtest_main Threads::Threads)
      target_include_directories(test_${area} PRIVATE ${PROJECT_SOURCE_DIR}/src)
      target_compile_definitions(test_${area} PRIVATE
        BIPED_EXE="$<TARGET_FILE:biped>"
        BIPED_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        BIPED_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
      add_dependencies(test_${area} biped)
      gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60
                           WORKING_DIRECTORY ${PROJECT_BINARY_DIR} PROPERTIES TIMEOUT 600)
    endif()
  endif()
endforeach()

if(benchmark_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench)
  file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
  add_executable(biped_bench ${bench_srcs})
  target_link_libraries(biped_bench PRIVATE biped_all benchmark::benchmark Threads::Threads)
  target_include_directories(biped_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)  # the integrators' A/B rows
  target_compile_definitions(biped_bench PRIVATE BIPED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(biped_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

# A few seconds of every libFuzzer target (clang build in build-fuzz/); skipped when
# clang is not installed. `make fuzz` runs them for a minute each.
add_test(NAME FuzzSmoke COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh 3
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(FuzzSmoke PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
                     ENVIRONMENT "FUZZ_BUILD=${PROJECT_BINARY_DIR}/fuzz-build")

# The installed package: cmake --install to a temporary prefix, examples/ configured
# against it with find_package(biped), built and run (tests/install/install_examples.sh).
add_test(NAME InstallExamples
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_examples.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(InstallExamples PROPERTIES TIMEOUT 600)
