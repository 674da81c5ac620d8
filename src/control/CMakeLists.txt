biped_library(control SOURCES lqr.cc controller.cc trajectory.cc metrics.cc DEPS biped_plant)
