# Five small programs against the installed biped package, nothing else:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<biped install prefix>
#   cmake --build build-examples && build-examples/balance_lqr
cmake_minimum_required(VERSION 3.16)
project(biped_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# Debian's Simbody is built without NDEBUG; code that reaches its headers must match
# (biped's public headers do not include them, so this is only a precaution).
set(CMAKE_CXX_FLAGS_RELEASE "-O2")

find_package(biped REQUIRED)

foreach(example balance_lqr train_evaluate identify_log push_episode policy_gains)
  add_executable(${example} ${example}.cc)
  target_link_libraries(${example} PRIVATE biped::biped)
endforeach()
