biped_library(identify SOURCES motion_log.cc differentiator.cc torque_signal.cc fit_parameters.cc prepared_log.cc
              uncertainty.cc equation_error.cc output_error.cc validation.cc log_consistency.cc score.cc identify.cc settings.cc recorder.cc
              result.cc shooting.cc output_prediction.cc bounded_solve.cc
              DEPS biped_control Ceres::ceres PRIVATE_DEPS yaml-cpp)
