cmake_minimum_required(VERSION 3.25)
project(liqdem VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5 probes with a C compile

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

# Warnings apply to our own targets only; -Werror is left to CI-free local choice.
function(liqdem_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()

# scripts/fuzz.sh: every target instrumented for libFuzzer with AddressSanitizer and
# UndefinedBehaviorSanitizer, plus the fuzz targets in fuzz/ (clang only).
option(LIQDEM_FUZZ "build the libFuzzer targets in fuzz/ (clang; see scripts/fuzz.sh)" OFF)
if(LIQDEM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

enable_testing()
# The layers' include rules, checked on every build and by ctest (label architecture).
add_custom_target(liqdem_layer_check ALL
  COMMAND ${CMAKE_COMMAND} -DLIQDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
  COMMENT "Checking the layers' includes")
add_test(NAME architecture_layers
         COMMAND ${CMAKE_COMMAND} -DLIQDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
set_tests_properties(architecture_layers PROPERTIES LABELS architecture)
add_subdirectory(core)
add_subdirectory(server)
add_subdirectory(cli)
add_subdirectory(tests)
add_subdirectory(bench)
if(LIQDEM_FUZZ)
  add_subdirectory(fuzz)
else()
  # A few seconds of each fuzz target (and its saved crash inputs) in the default suite, from a
  # fixed seed; it builds them with clang-14 in build-fuzz/ (the script's folder, shared with its
  # other runs) first, and skips only if clang-14 is absent (docs/fuzzing.md).
  # result_sealed (libhdf5 on crafted files, whose defects are open) runs only when named.
  add_test(NAME fuzz_short COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --time 5 --seed 1 --only case,sweep,http,result)
  set_tests_properties(fuzz_short PROPERTIES LABELS fuzz SKIP_RETURN_CODE 77 TIMEOUT 1800)
endif()
