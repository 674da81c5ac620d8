biped_library(report SOURCES svg_plot.cc plots.cc html_report.cc identify_output.cc DEPS biped_io biped_identify)
