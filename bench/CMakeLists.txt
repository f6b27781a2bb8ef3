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
