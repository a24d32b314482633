cmake_minimum_required(VERSION 3.22)
project(fuselab VERSION 0.1.0 LANGUAGES C CXX)

# FuseLab: learning behavior weights from demonstration, on a Bullet-simulated Pioneer 3-DX.
# One static library per src/ module (dependencies point one way, see docs/architecture.md),
# a thin `fuselab` executable, tests mirroring src/ and Google Benchmarks.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# The same bytes from GCC and Clang (docs/toolchain.md, "Floating point"): no contraction of a*b+c into
# an FMA, whatever -march a user adds; no -ffast-math anywhere.
add_compile_options(-ffp-contract=off)

option(FUSELAB_WERROR "Treat warnings as errors (CI)" OFF)
option(FUSELAB_BUILD_TESTS "Build the tests" ON)
option(FUSELAB_BUILD_BENCH "Build the Google Benchmarks" ON)
option(FUSELAB_FUZZ "Build the libFuzzer harnesses (clang only)" OFF)
option(FUSELAB_PYTHON "Build the Python module (pybind11; docs/python.md)" ON)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
# Bullet: float build, through pkg-config (docs/toolchain.md, traps 1 and 2). Never define BT_USE_DOUBLE_PRECISION.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# PLplot's C++ binding (libplplot-dev) for the report's figures; its pngcairo device is
# plplot-driver-cairo, loaded by PLplot at run time (docs/toolchain.md).
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)
# libdeflate (libdeflate-dev): the deflate of the PNGs FuseLab writes itself (render/image.h).
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED CONFIG)
find_package(assimp REQUIRED CONFIG)
find_package(sdformat12 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(PNG REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(Threads REQUIRED)

# Where data files (models/, worlds/, config/) live: the source tree for a build, the prefix when installed.
set(FUSELAB_SOURCE_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
set(FUSELAB_INSTALL_DATA_DIR "${CMAKE_INSTALL_DATADIR}/fuselab")

function(fuselab_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(FUSELAB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# fuselab_module(NAME [TARGET LIB] DEPS...): a static library from src/NAME/*.cpp, target fuselab_NAME
# (or LIB), alias and exported name fuselab::NAME.
set(FUSELAB_MODULES "")
function(fuselab_module name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "TARGET" "")
  set(lib fuselab_${name})
  if(arg_TARGET)
    set(lib ${arg_TARGET})
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp")
  if(NOT srcs)  # a module whose sources have not landed yet still links
    file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/empty_${name}.cpp" "namespace fuselab {}\n")
    set(srcs "${CMAKE_CURRENT_BINARY_DIR}/empty_${name}.cpp")
  endif()
  add_library(${lib} STATIC ${srcs})
  add_library(fuselab::${name} ALIAS ${lib})
  target_include_directories(${lib} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fuselab>)
  target_link_libraries(${lib} PUBLIC ${arg_UNPARSED_ARGUMENTS})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${name})
  fuselab_warnings(${lib})
  set(FUSELAB_MODULES ${FUSELAB_MODULES} ${lib} PARENT_SCOPE)
endfunction()

# The commit in every output's provenance: refreshed at every build, not only at configure time.
add_custom_target(fuselab_commit_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/fuselab_commit.h
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/commit.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/fuselab_commit.h
  COMMENT "FuseLab commit")
fuselab_module(core Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json)
add_dependencies(fuselab_core fuselab_commit_header)
target_include_directories(fuselab_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(fuselab_core PRIVATE
  FUSELAB_SOURCE_DATA_DIR="${FUSELAB_SOURCE_DATA_DIR}"
  FUSELAB_INSTALL_DATA_DIR="${FUSELAB_INSTALL_DATA_DIR}"
  FUSELAB_VERSION="${PROJECT_VERSION}")
fuselab_module(world fuselab_core PkgConfig::BULLET)
# sdformat is private to the world module: its headers are slow (docs/toolchain.md, trap 10) and force -std=c++17.
target_link_libraries(fuselab_world PRIVATE sdformat12::sdformat12 assimp::assimp)
fuselab_module(robot fuselab_world)
target_link_libraries(fuselab_robot PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2)
fuselab_module(render fuselab_world PNG::PNG PkgConfig::LIBDEFLATE)
# OSMesa is not linked: renderer.cpp loads it with dlopen at the first Renderer (a run that never renders
# never maps it, nor the libLLVM it pulls in). pkg-config gives its header and its file; the soname
# (read from the file with objdump; else the resolved file's path) is what renderer.cpp opens.
target_include_directories(fuselab_render PRIVATE $<TARGET_PROPERTY:PkgConfig::OSMESA,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_options(fuselab_render PRIVATE $<TARGET_PROPERTY:PkgConfig::OSMESA,INTERFACE_COMPILE_OPTIONS>)
find_library(FUSELAB_OSMESA_FILE NAMES ${OSMESA_LIBRARIES} HINTS ${OSMESA_LIBRARY_DIRS} REQUIRED)
file(REAL_PATH "${FUSELAB_OSMESA_FILE}" FUSELAB_OSMESA_REAL)
set(FUSELAB_OSMESA_LIBRARY "${FUSELAB_OSMESA_REAL}")
if(CMAKE_OBJDUMP)
  execute_process(COMMAND ${CMAKE_OBJDUMP} -p "${FUSELAB_OSMESA_REAL}" OUTPUT_VARIABLE osmesa_dump ERROR_QUIET)
  if(osmesa_dump MATCHES "SONAME[ \t]+([^ \t\r\n]+)")
    set(FUSELAB_OSMESA_LIBRARY "${CMAKE_MATCH_1}")
  endif()
endif()
message(STATUS "FuseLab renders with OSMesa loaded at run time: ${FUSELAB_OSMESA_LIBRARY}")
target_compile_definitions(fuselab_render PRIVATE FUSELAB_OSMESA_LIBRARY="${FUSELAB_OSMESA_LIBRARY}")
target_link_libraries(fuselab_render PRIVATE assimp::assimp ${CMAKE_DL_LIBS})
fuselab_module(sensors fuselab_render)
fuselab_module(behaviors fuselab_sensors)
fuselab_module(learning fuselab_core)
fuselab_module(demo fuselab_core)
fuselab_module(sim fuselab_demo fuselab_learning fuselab_behaviors fuselab_sensors fuselab_robot)
fuselab_module(parallel fuselab_core)
# The report's figures as PNGs (PLplot, pngcairo): plain typed data in, no experiment types.
fuselab_module(plot fuselab_core PkgConfig::PLPLOT)
fuselab_module(experiment fuselab_sim fuselab_parallel fuselab_plot Threads::Threads)
# The measurements of `fuselab bench` and the rigs bench/*.cpp share (docs/performance.md). Its target is
# fuselab_bench_module: fuselab_bench is the Google Benchmark program (bench/CMakeLists.txt).
fuselab_module(bench TARGET fuselab_bench_module fuselab_experiment)

# `fuselab teach`: the HTTP + WebSocket server (Boost.Beast, header-only) and the live session; on the
# top floor beside app (docs/architecture.md): it uses experiment, sim and render, nothing uses it.
find_package(Boost 1.74 REQUIRED)
fuselab_module(web fuselab_experiment Boost::headers Threads::Threads)

# The whole library as one target, for the executable and for users' find_package(fuselab).
add_library(fuselab_all INTERFACE)
add_library(fuselab::fuselab ALIAS fuselab_all)
target_link_libraries(fuselab_all INTERFACE ${FUSELAB_MODULES})
set_target_properties(fuselab_all PROPERTIES EXPORT_NAME fuselab)

file(GLOB app_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/app/*.cpp")
add_executable(fuselab ${app_srcs})
target_link_libraries(fuselab PRIVATE fuselab_all CLI11::CLI11)
target_include_directories(fuselab PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
fuselab_warnings(fuselab)
if(FUSELAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  target_link_libraries(fuselab PRIVATE benchmark::benchmark)
  target_compile_definitions(fuselab PRIVATE FUSELAB_HAVE_BENCHMARK=1)
endif()

# `import fuselab` (src/python, docs/python.md): on the top floor beside app; it uses the modules it
# binds, nothing uses it. Built for Debian's /usr/bin/python3 into build/<preset>/python/fuselab.
if(FUSELAB_PYTHON)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
  find_package(Python REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 REQUIRED CONFIG)
  set(FUSELAB_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR}/python/fuselab)
  file(GLOB python_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/python/*.cpp")
  file(GLOB python_files CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/python/fuselab/*.py")
  pybind11_add_module(fuselab_python MODULE NO_EXTRAS ${python_srcs})
  target_link_libraries(fuselab_python PRIVATE fuselab_all)
  target_include_directories(fuselab_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  set_target_properties(fuselab_python PROPERTIES OUTPUT_NAME _fuselab LIBRARY_OUTPUT_DIRECTORY ${FUSELAB_PYTHON_DIR})
  fuselab_warnings(fuselab_python)
  # the package's Python files beside the native module, copied whenever they change
  set(python_copies "")
  foreach(f ${python_files})
    get_filename_component(name ${f} NAME)
    add_custom_command(OUTPUT ${FUSELAB_PYTHON_DIR}/${name} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${FUSELAB_PYTHON_DIR}/${name}
      DEPENDS ${f} COMMENT "python/fuselab/${name}")
    list(APPEND python_copies ${FUSELAB_PYTHON_DIR}/${name})
  endforeach()
  add_custom_target(fuselab_python_files ALL DEPENDS ${python_copies})
  add_dependencies(fuselab_python fuselab_python_files)
  # PREFIX/lib/python3/dist-packages/fuselab: Debian's python3 finds it for PREFIX /usr; any other
  # prefix goes on PYTHONPATH (docs/python.md)
  install(TARGETS fuselab_python LIBRARY DESTINATION lib/python3/dist-packages/fuselab)
  install(FILES ${python_files} DESTINATION lib/python3/dist-packages/fuselab)
endif()

if(FUSELAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FUSELAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FUSELAB_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Install: binary, libraries, headers, data, and an exported package for find_package(fuselab).
install(TARGETS fuselab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${FUSELAB_MODULES} fuselab_all EXPORT fuselabTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fuselab FILES_MATCHING PATTERN "*.h"
  PATTERN "web/page" EXCLUDE)  # the page is data: share/fuselab/web below
install(DIRECTORY models worlds config DESTINATION ${FUSELAB_INSTALL_DATA_DIR})
# the page `fuselab teach` serves: share/fuselab/web (web/teach.h default_page_dir)
install(DIRECTORY src/web/page/ DESTINATION ${FUSELAB_INSTALL_DATA_DIR}/web OPTIONAL)
# the measurement `fuselab bench --teach` runs (bench/teach_latency.h): share/fuselab/bench
install(FILES tests/web/browser/latency.py tests/web/browser/browser.py DESTINATION ${FUSELAB_INSTALL_DATA_DIR}/bench)
include(CMakePackageConfigHelpers)
install(EXPORT fuselabTargets NAMESPACE fuselab:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fuselab)
configure_package_config_file(cmake/fuselabConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/fuselabConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fuselab)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fuselabConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fuselabConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/fuselabConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fuselab)
