biped_library(report SOURCES svg_plot.cc DEPS biped_io)
