# Google Benchmark micro-benchmarks (built by default, not run by ctest): bench/*_bench.cpp.
file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
if(srcs)
  add_executable(fuselab_bench ${srcs})
  target_link_libraries(fuselab_bench PRIVATE fuselab_all benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(fuselab_bench PRIVATE FUSELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  fuselab_warnings(fuselab_bench)
endif()
