# libFuzzer targets (clang only; scripts/fuzz.sh configures build-fuzz with -DLIQDEM_FUZZ=ON, which
# builds everything with -fsanitize=fuzzer-no-link,address,undefined, see the top CMakeLists).
function(liqdem_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  liqdem_warnings(${name})
endfunction()

liqdem_fuzz_target(liqdem_fuzz_case case_fuzz.cpp)
target_link_libraries(liqdem_fuzz_case PRIVATE liqdem_core)

liqdem_fuzz_target(liqdem_fuzz_sweep sweep_fuzz.cpp)
target_link_libraries(liqdem_fuzz_sweep PRIVATE liqdem_core)

liqdem_fuzz_target(liqdem_fuzz_http http_fuzz.cpp)
target_link_libraries(liqdem_fuzz_http PRIVATE liqdem_service)

liqdem_fuzz_target(liqdem_fuzz_result result_fuzz.cpp)
target_link_libraries(liqdem_fuzz_result PRIVATE liqdem_core)

# The same reader with libhdf5's checksum comparisons made to pass: what a crafted file whose
# checksums were recomputed reaches (result_fuzz.cpp). The replacements must be in the
# executable's dynamic symbol table to take libhdf5's calls.
liqdem_fuzz_target(liqdem_fuzz_result_sealed result_fuzz.cpp)
target_compile_definitions(liqdem_fuzz_result_sealed PRIVATE LIQDEM_FUZZ_SEALED)
target_link_libraries(liqdem_fuzz_result_sealed PRIVATE liqdem_core)
target_link_options(liqdem_fuzz_result_sealed PRIVATE
  -Wl,--export-dynamic-symbol=H5F_get_checksums -Wl,--export-dynamic-symbol=H5_checksum_fletcher32)

# Writes the HDF5 seed of liqdem_fuzz_result (a small result with every kind of group).
add_executable(liqdem_fuzz_result_seed result_seed.cpp)
target_link_libraries(liqdem_fuzz_result_seed PRIVATE liqdem_core)
liqdem_warnings(liqdem_fuzz_result_seed)
