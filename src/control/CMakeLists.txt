biped_library(control SOURCES lqr.cc controller.cc trajectory.cc DEPS biped_plant)
