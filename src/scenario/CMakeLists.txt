biped_library(scenario SOURCES scenario_spec.cc runner.cc robustness.cc
              DEPS biped_control PRIVATE_DEPS yaml-cpp)
