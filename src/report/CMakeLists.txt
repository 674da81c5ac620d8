# The output layer: turning results into files (CSV, JSON, SVG, Markdown, HTML). It
# sits above the jobs whose results it writes; nothing below it writes files.
file(GLOB BIPED_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
biped_library(report SOURCES ${BIPED_REPORT_SOURCES}
              DEPS biped_io biped_model biped_scenario biped_learn biped_identify biped_sweep)
