biped_library(io SOURCES atomic_file.cc csv.cc json.cc yaml_fields.cc DEPS yaml-cpp Eigen3::Eigen)
