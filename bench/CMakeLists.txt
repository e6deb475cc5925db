find_package(benchmark REQUIRED)

# One file per hot path, one executable: ./build/bench/quadlab_bench
add_executable(quadlab_bench
  bench_ilqr.cpp
  bench_lqr.cpp
  bench_tvlqr.cpp
  bench_closed_loop.cpp
  bench_mpc.cpp
  bench_riccati.cpp
)
target_link_libraries(quadlab_bench PRIVATE quadlab::core benchmark::benchmark_main)

# Sweeps run on the server's thread pool (server/sweep: core and threads only).
if(TARGET quadlab_sweep)
  target_sources(quadlab_bench PRIVATE bench_sweep.cpp)
  target_link_libraries(quadlab_bench PRIVATE quadlab_sweep)
endif()
