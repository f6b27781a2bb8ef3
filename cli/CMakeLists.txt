# The command line. Its code is part of liqdem_service (so tests drive it in-process);
# the liqdem executable adds main() and, once they exist, the core's plots.
target_sources(liqdem_service PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/CliApp.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ProgressDisplay.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ServiceClient.cpp)

add_executable(liqdem liqdem.cpp)
target_link_libraries(liqdem PRIVATE liqdem_service)
liqdem_warnings(liqdem)
# plot_result is declared in cli/ResultPlot.hpp; until the core implements it (in
# core/output/ResultPlot.cpp), `liqdem plot` reports that this build cannot plot.
if(EXISTS ${PROJECT_SOURCE_DIR}/core/output/ResultPlot.cpp)
  target_compile_definitions(liqdem PRIVATE LIQDEM_HAVE_RESULT_PLOT)
endif()
