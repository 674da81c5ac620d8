biped_library(model SOURCES biped_model.cc model_yaml.cc mass_schedule.cc DEPS biped_io PRIVATE_DEPS yaml-cpp)
