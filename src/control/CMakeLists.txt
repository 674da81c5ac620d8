biped_library(control SOURCES lqr.cc controller.cc trajectory.cc metrics.cc actuation_margin.cc episode.cc DEPS biped_plant)
