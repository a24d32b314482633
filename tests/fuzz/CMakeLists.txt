# libFuzzer harnesses (clang only; the fuzz preset turns FUSELAB_FUZZ on and compiles everything with
# -fsanitize=fuzzer-no-link,address,undefined). One executable per input format: fuzz_NAME from
# NAME_fuzz.cpp, seed corpus in corpus/NAME/. tools/fuzz builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FUSELAB_FUZZ needs clang (use the fuzz preset)")
endif()

function(fuselab_fuzzer name)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cpp ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_compile_definitions(fuzz_${name} PRIVATE FUSELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  fuselab_warnings(fuzz_${name})
endfunction()

fuselab_fuzzer(sdf)
target_link_libraries(fuzz_sdf PRIVATE fuselab_world)
fuselab_fuzzer(urdf)
target_link_libraries(fuzz_urdf PRIVATE fuselab_robot)
fuselab_fuzzer(robot_config)
target_link_libraries(fuzz_robot_config PRIVATE fuselab_sim)
fuselab_fuzzer(recording)
target_link_libraries(fuzz_recording PRIVATE fuselab_learning)
# The CLI parsers live in the app: compile its common.cpp into the harness (nothing is moved).
fuselab_fuzzer(cli ${PROJECT_SOURCE_DIR}/src/app/common.cpp)
target_link_libraries(fuzz_cli PRIVATE fuselab_all CLI11::CLI11)
# WorldDesc straight from the bytes: check_world_desc, then World, steps and ray casts (no libsdformat).
fuselab_fuzzer(world_desc)
target_link_libraries(fuzz_world_desc PRIVATE fuselab_sensors)
