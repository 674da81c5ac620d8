cmake_minimum_required(VERSION 3.16)
project(biped VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)          # not 20: SimTK 3.7 index types break under C++20
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Debian's Simbody is built without NDEBUG and StateImpl.h changes class layout under
# it (a Release build then segfaults in realizeTopology). So no target defines NDEBUG;
# src/plant/simbody_plant.cc refuses to compile if it ever is.
set(CMAKE_CXX_FLAGS_RELEASE "-O2")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g")

option(BIPED_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(BIPED_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(BIPED_FUZZ)
  # Instrument everything for coverage; the fuzz targets add the libFuzzer main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(BIPED_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Simbody 3.7 REQUIRED CONFIG)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(CLI11 QUIET CONFIG)
find_package(Threads REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# biped_library(<area> SOURCES ... DEPS ... [PRIVATE_DEPS ...]): one static library per
# src/ folder, so the dependency arrows between folders are visible here and stay
# one-way. Public headers live in include/biped/<area>/, internal ones in src/<area>/.
# Exported as biped::<area>; biped::biped is all of them.
function(biped_library area)
  cmake_parse_arguments(BL "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT BL_SOURCES)  # headers only
    add_library(biped_${area} INTERFACE)
    add_library(biped::${area} ALIAS biped_${area})
    target_include_directories(biped_${area}
      INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(biped_${area} INTERFACE ${BL_DEPS})
    set_target_properties(biped_${area} PROPERTIES EXPORT_NAME ${area})
    install(TARGETS biped_${area} EXPORT bipedTargets)
    return()
  endif()
  add_library(biped_${area} STATIC ${BL_SOURCES})
  add_library(biped::${area} ALIAS biped_${area})
  target_include_directories(biped_${area}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(biped_${area} PUBLIC ${BL_DEPS} PRIVATE ${BL_PRIVATE_DEPS})
  target_compile_options(biped_${area} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  set_target_properties(biped_${area} PROPERTIES EXPORT_NAME ${area} OUTPUT_NAME biped_${area})
  install(TARGETS biped_${area} EXPORT bipedTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

add_subdirectory(src)

# A diagnostic of docs/identify.md (noise on uneven steps), built only when asked for:
# cmake --build build --target uneven_noise_check.
add_executable(uneven_noise_check EXCLUDE_FROM_ALL calibration/uneven_noise_check.cc)
target_link_libraries(uneven_noise_check PRIVATE biped_all)

# Install: headers, libraries, the program, and a package config so that another
# project does find_package(biped) and links biped::biped (examples/ is one).
install(DIRECTORY include/biped DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT bipedTargets NAMESPACE biped:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/biped)
configure_package_config_file(cmake/bipedConfig.cmake.in
  ${PROJECT_BINARY_DIR}/bipedConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/biped)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/bipedConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/bipedConfig.cmake ${PROJECT_BINARY_DIR}/bipedConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/biped)

if(BIPED_FUZZ)
  add_subdirectory(tests/fuzz)
else()
  enable_testing()
  add_subdirectory(tests)
endif()

# The Python package (python/): bindings of the library and a Gymnasium-style environment
# (after enable_testing(), so that its tests are in ctest).
option(BIPED_PYTHON "Build the Python module (pybind11)" ON)
if(BIPED_PYTHON AND NOT BIPED_FUZZ AND NOT BIPED_SANITIZE)  # a sanitized module needs its runtime preloaded
  add_subdirectory(python)
endif()
