find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per src/ module: tests/MODULE/*_test.cpp, linked against that module only,
# so a module's tests build without the rest. End-to-end tests live in tests/e2e.
set(FUSELAB_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
function(fuselab_tests module)
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp")
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${module} ${srcs})
  target_link_libraries(test_${module} PRIVATE ${ARGN} GTest::gtest_main)
  # tests/support/*.h, shared by the tests: "support/expect_input_error.h", "support/test_worlds.h"
  target_include_directories(test_${module} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(test_${module} PRIVATE
    FUSELAB_TEST_DATA_DIR="${FUSELAB_TEST_DATA_DIR}"
    FUSELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FUSELAB_BINARY="$<TARGET_FILE:fuselab>")
  fuselab_warnings(test_${module})
  # End-to-end tests are the longest (the resume test kills and resumes seven paper runs): on a machine
  # with no timings of an earlier run, ctest starts them first instead of leaving them for the end.
  set(cost 0)
  if(module STREQUAL "e2e")
    set(cost 1000)
  endif()
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "DISPLAY=" LABELS ${module} COST ${cost})
endfunction()
foreach(m core parallel world robot render sensors behaviors learning demo sim experiment)
  fuselab_tests(${m} fuselab_${m})
endforeach()
# plot's tests decode the PNGs with render's libpng reader (render/image.h)
fuselab_tests(plot fuselab_plot fuselab_render)
fuselab_tests(bench fuselab::bench)  # its library target is fuselab_bench_module (CMakeLists.txt)
fuselab_tests(app fuselab_all)
fuselab_tests(e2e fuselab_all)
if(TARGET test_app)
  add_dependencies(test_app fuselab)
endif()
if(TARGET test_e2e)
  add_dependencies(test_e2e fuselab)
endif()
