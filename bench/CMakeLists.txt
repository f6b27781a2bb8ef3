# Benchmarks are programs, not tests: they print particle-steps per second and ratios.
# The settled bed both DEM benchmarks time (deposited once, cached in bench-cache/).
add_library(liqdem_bench_bed STATIC SettledBed.cpp)
target_link_libraries(liqdem_bench_bed PUBLIC liqdem_core)
liqdem_warnings(liqdem_bench_bed)

add_executable(liqdem_packing_bench packing_bench.cpp)
target_link_libraries(liqdem_packing_bench PRIVATE liqdem_bench_bed CLI11::CLI11)
liqdem_warnings(liqdem_packing_bench)

# Pore water: the coupled step against the dry step on the same settled bed.
add_executable(liqdem_water_bench water_bench.cpp)
target_link_libraries(liqdem_water_bench PRIVATE liqdem_bench_bed CLI11::CLI11)
liqdem_warnings(liqdem_water_bench)

# The job service: submissions per second and status latency over loopback.
add_executable(liqdem_service_bench service_bench.cpp)
target_link_libraries(liqdem_service_bench PRIVATE liqdem_service)
liqdem_warnings(liqdem_service_bench)

# Google Benchmark micro-benchmarks of the step's parts: pair law, list build, whole step.
add_executable(liqdem_kernels_bench kernels_bench.cpp)
target_link_libraries(liqdem_kernels_bench PRIVATE liqdem_bench_bed benchmark::benchmark)
liqdem_warnings(liqdem_kernels_bench)

# Real stages from the shipped examples (run_case) against the packing bench's rate for the same N.
add_executable(liqdem_stage_bench stage_bench.cpp)
target_link_libraries(liqdem_stage_bench PRIVATE liqdem_bench_bed CLI11::CLI11)
liqdem_warnings(liqdem_stage_bench)
