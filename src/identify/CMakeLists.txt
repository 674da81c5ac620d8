biped_library(identify SOURCES motion_log.cc differentiator.cc fit_parameters.cc prepared_log.cc
              uncertainty.cc equation_error.cc output_error.cc identify.cc recorder.cc
              DEPS biped_control biped_report Ceres::ceres PRIVATE_DEPS yaml-cpp)
