find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per src/ module: tests/MODULE/*_test.cpp, linked against that module only,
# so a module's tests build without the rest. End-to-end tests live in tests/e2e.
set(FUSELAB_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
# The tests that need the machine's powers (mount and user namespaces, signals, child processes, ffmpeg,
# the temp dir) carry a label of their own (below): .ci/run runs them again as an unprivileged user and in a
# chroot (docs/reliability.md, "Where the tests run"). MACHINE_TESTS is their gtest filter per module; their
# label is MODULE_machine (one label: gtest_discover_tests passes no list), matched by -L machine and -L MODULE.
set(MACHINE_TESTS_app "OutputFailure*:Outputs/OutputFailure*:OutputFailureResume*:MountNamespaceSkip*:Signals*:Video*")
set(MACHINE_TESTS_demo "LiveJoystick*")
# Not labelled: tests/e2e's Resume (kills and resumes paper runs, its own children only; ~6 min at -j2),
# checked as a normal user and in a chroot with the whole suite (docs/reliability.md, "Where the tests run").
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
  if(DEFINED MACHINE_TESTS_${module})
    gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${MACHINE_TESTS_${module}}"
      PROPERTIES ENVIRONMENT "DISPLAY=" LABELS ${module} COST ${cost})
    gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 TEST_FILTER "${MACHINE_TESTS_${module}}"
      PROPERTIES ENVIRONMENT "DISPLAY=" LABELS "${module}_machine" COST ${cost})
  else()
    gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "DISPLAY=" LABELS ${module} COST ${cost})
  endif()
endfunction()
foreach(m core parallel world robot render sensors behaviors learning demo sim experiment)
  fuselab_tests(${m} fuselab_${m})
endforeach()
# plot's tests decode the PNGs with render's libpng reader (render/image.h)
fuselab_tests(plot fuselab_plot fuselab_render)
fuselab_tests(bench fuselab::bench)  # its library target is fuselab_bench_module (CMakeLists.txt)
fuselab_tests(app fuselab_all)
fuselab_tests(e2e fuselab_all)
# the web module's tests start `fuselab teach` in a network namespace of their own (tests/web/web_client.h)
fuselab_tests(web fuselab_web)
if(TARGET test_web)
  add_dependencies(test_web fuselab)
endif()
# the page's headless-Chromium tests, when they have landed
include(${CMAKE_CURRENT_SOURCE_DIR}/web/browser/browser_tests.cmake OPTIONAL)
if(TARGET test_app)
  add_dependencies(test_app fuselab)
endif()
if(TARGET test_e2e)
  add_dependencies(test_e2e fuselab)
endif()

# The Python module's tests (tests/python, pytest from Debian's python3-pytest): `import fuselab` from
# the build folder and from an install prefix, and the module against the command line. Label python.
if(TARGET fuselab_python)
  # a counting operator new that test_allocation.py preloads into python3
  add_library(fuselab_new_counter SHARED ${CMAKE_CURRENT_SOURCE_DIR}/python/new_counter.cpp)
  add_test(NAME python COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/python")
  set_tests_properties(python PROPERTIES LABELS python TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;FUSELAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};FUSELAB_BINARY=$<TARGET_FILE:fuselab>;FUSELAB_BUILD_DIR=${PROJECT_BINARY_DIR};FUSELAB_NEW_COUNTER=$<TARGET_FILE:fuselab_new_counter>;DISPLAY=")
endif()

# The sweep scripts on real schedulers (docs/reliability.md, Sweeps): tests/tools/*.sh, label `sweep`
# beside `slurm` / `parallel`. They install Debian packages when missing and the Slurm one runs its own
# cluster as root, so tools/test and tools/asan leave them out (-LE sweep) and .ci/run runs them as a
# step of their own: `ctest --test-dir build/release -L sweep`. The cluster is a fixture: started by
# sweep_slurm_start, stopped by its recorded PIDs in sweep_slurm_stop, which ctest runs after a failure too.
set(sweep_env "FUSELAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "FUSELAB_BINARY=$<TARGET_FILE:fuselab>" "DISPLAY=")
set(slurm_dir "${CMAKE_CURRENT_BINARY_DIR}/slurm_cluster")
add_test(NAME sweep_packages COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tools/sweep_packages.sh")
set_tests_properties(sweep_packages PROPERTIES FIXTURES_SETUP sweep_packages TIMEOUT 900)
add_test(NAME sweep_slurm_start COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tools/slurm_test.sh" start "${slurm_dir}")
add_test(NAME sweep_slurm COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tools/slurm_test.sh" sweep "${slurm_dir}")
add_test(NAME sweep_slurm_stop COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tools/slurm_test.sh" stop "${slurm_dir}")
set_tests_properties(sweep_slurm_start PROPERTIES FIXTURES_SETUP slurm_cluster FIXTURES_REQUIRED sweep_packages TIMEOUT 600)
set_tests_properties(sweep_slurm PROPERTIES FIXTURES_REQUIRED slurm_cluster TIMEOUT 1200)
set_tests_properties(sweep_slurm_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster TIMEOUT 60)
set_tests_properties(sweep_slurm_start sweep_slurm sweep_slurm_stop PROPERTIES
  LABELS "slurm;sweep" ENVIRONMENT "${sweep_env}" SKIP_RETURN_CODE 77)
add_test(NAME sweep_parallel COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tools/sweep_parallel_test.sh"
  "${CMAKE_CURRENT_BINARY_DIR}/sweep_parallel")
set_tests_properties(sweep_parallel PROPERTIES FIXTURES_REQUIRED sweep_packages TIMEOUT 1200)
set_tests_properties(sweep_parallel PROPERTIES LABELS "parallel;sweep" ENVIRONMENT "${sweep_env}")
set_tests_properties(sweep_packages PROPERTIES LABELS "sweep" ENVIRONMENT "${sweep_env}")

# GCC and Clang give the same bytes (docs/reliability.md, "The same bytes from GCC and Clang"): builds the
# clang-release preset's fuselab and sim tests, then compares `fuselab paper --jobs 2` of both builds and
# the golden state hash. About 10 min on 2 cores, so only when asked for: `ctest --preset release -L compilers`
# (tools/test and tools/asan leave the label out).
add_test(NAME compare_compilers COMMAND "${PROJECT_SOURCE_DIR}/tools/compare-compilers" "${CMAKE_CURRENT_BINARY_DIR}/compare_compilers")
set_tests_properties(compare_compilers PROPERTIES LABELS "compilers" TIMEOUT 3600)
