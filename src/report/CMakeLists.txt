biped_library(report SOURCES svg_safety.cc svg_plot.cc plots.cc html_report.cc DEPS biped_io biped_model)
