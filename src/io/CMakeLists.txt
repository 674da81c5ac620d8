biped_library(io SOURCES atomic_file.cc csv.cc json.cc yaml_fields.cc
              DEPS Eigen3::Eigen Threads::Threads PRIVATE_DEPS yaml-cpp)
