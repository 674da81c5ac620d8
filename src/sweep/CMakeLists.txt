biped_library(sweep SOURCES sweep_spec.cc sweep_runner.cc DEPS biped_learn Threads::Threads
              PRIVATE_DEPS yaml-cpp)
