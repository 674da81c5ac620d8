biped_library(plant SOURCES plant.cc analytic_plant.cc simbody_plant.cc linearize.cc actuator.cc
              DEPS biped_model PRIVATE_DEPS SimTKsimbody SimTKmath SimTKcommon)
