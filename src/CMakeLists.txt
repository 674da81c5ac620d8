# Folders in dependency order: each may use only those above it.
set(BIPED_AREAS core io model plant control identify learn sweep scenario report)
foreach(area ${BIPED_AREAS})
  add_subdirectory(${area})
endforeach()

# biped::biped, every library: what a user's project links.
add_library(biped_all INTERFACE)
add_library(biped::biped ALIAS biped_all)
foreach(area ${BIPED_AREAS})
  target_link_libraries(biped_all INTERFACE biped_${area})
endforeach()
set_target_properties(biped_all PROPERTIES EXPORT_NAME biped)
install(TARGETS biped_all EXPORT bipedTargets)

# The command-line program: every src/cli/*.cc registers one subcommand.
file(GLOB BIPED_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(biped ${BIPED_CLI_SOURCES})
target_link_libraries(biped PRIVATE biped_all yaml-cpp Threads::Threads)
target_include_directories(biped PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(biped PRIVATE -Wall -Wextra -Wno-unused-parameter)
set_target_properties(biped PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS biped RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The program's default files (models/scenarios/...) are found from any working
# directory: the source tree of this build, else the installed copy (cli/command.h dataFile).
target_compile_definitions(biped PRIVATE
  BIPED_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}"
  BIPED_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/biped")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models DESTINATION ${CMAKE_INSTALL_DATADIR}/biped)
