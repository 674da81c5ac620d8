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
find_package(CLI11 QUIET CONFIG)
find_package(Threads REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)

# biped_library(<area> SOURCES ... DEPS ...): one static library per src/ folder,
# so the dependency arrows between folders are visible here and stay one-way.
function(biped_library area)
  cmake_parse_arguments(BL "" "" "SOURCES;DEPS" ${ARGN})
  add_library(biped_${area} STATIC ${BL_SOURCES})
  target_include_directories(biped_${area} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(biped_${area} PUBLIC ${BL_DEPS})
  target_compile_options(biped_${area} PRIVATE -Wall -Wextra -Wno-unused-parameter)
endfunction()

add_subdirectory(src)

if(BIPED_FUZZ)
  add_subdirectory(tests/fuzz)
else()
  enable_testing()
  add_subdirectory(tests)
endif()
