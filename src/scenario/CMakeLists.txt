biped_library(scenario SOURCES scenario_spec.cc runner.cc scenario_plots.cc robustness.cc
              DEPS biped_control biped_report PRIVATE_DEPS yaml-cpp)
