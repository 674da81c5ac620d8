# nlohmann/json is header-only and used inside json.cc only: a build-time dependency,
# not part of the installed package's interface.
biped_library(io SOURCES atomic_file.cc csv.cc json.cc yaml_fields.cc
              DEPS biped_core Eigen3::Eigen
              PRIVATE_DEPS yaml-cpp $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
