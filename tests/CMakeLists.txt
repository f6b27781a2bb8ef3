# One GoogleTest binary per concern: tests/<concern>/*_test.cpp -> liqdem_<concern>_tests.
include(GoogleTest)
file(GLOB LIQDEM_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${LIQDEM_TEST_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(concern ${dir} NAME)
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*_test.cpp)
    if(sources)
      add_executable(liqdem_${concern}_tests ${sources})
      target_link_libraries(liqdem_${concern}_tests PRIVATE liqdem_core GTest::gtest_main)
      target_link_libraries(liqdem_${concern}_tests PRIVATE liqdem_service liqdem_cli)
      target_compile_definitions(liqdem_${concern}_tests PRIVATE
        LIQDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LIQDEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
      liqdem_warnings(liqdem_${concern}_tests)
      gtest_discover_tests(liqdem_${concern}_tests DISCOVERY_TIMEOUT 60
                           PROPERTIES LABELS ${concern})
    endif()
  endif()
endforeach()

# The web view in headless Chromium, driven by Selenium against a liqdemd of its own
# (tests/browser/web_view_test.py, docs/web.md); Debian's python, where python3-selenium installs.
add_test(NAME web_view_browser
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/web_view_test.py
                 --liqdemd $<TARGET_FILE:liqdemd> --artefacts ${CMAKE_CURRENT_BINARY_DIR}/browser)
set_tests_properties(web_view_browser PROPERTIES LABELS browser TIMEOUT 360)

# liqdemd --executor slurm against a real one-node Slurm that the script starts and stops itself
# (munge, slurmctld, slurmd from Debian's packages; tests/slurm/slurm_end_to_end.sh, docs/cluster.md).
add_test(NAME slurm_end_to_end
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_end_to_end.sh $<TARGET_FILE:liqdemd>
                 $<TARGET_FILE:liqdem> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_end_to_end PROPERTIES LABELS verification TIMEOUT 900 RUN_SERIAL TRUE)
