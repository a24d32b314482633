# The teach page in a real headless Chromium (tests/web/browser/*.py, label `web;browser`): Debian's
# chromium, chromium-driver and python3-selenium, driven by Debian's python3 (/usr/bin/python3, the
# one python3-selenium installs into). Each test runs `fuselab teach` in a network namespace of its
# own (the script re-executes itself under `unshare --net`), talks to it over loopback and stops it by
# its recorded pid. Without chromium the tests fail and say which packages are missing (tools/setup
# installs them). Included from tests/CMakeLists.txt.
find_program(FUSELAB_BROWSER_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FUSELAB_BROWSER_PYTHON)
  set(FUSELAB_BROWSER_PYTHON /usr/bin/python3)
endif()
set(_fuselab_browser_dir "${CMAKE_CURRENT_LIST_DIR}")
function(fuselab_browser_test name script timeout label)
  set(label_sep "")
  if(label)
    set(label_sep ";")
  endif()
  add_test(NAME ${name}
    COMMAND "${FUSELAB_BROWSER_PYTHON}" "${_fuselab_browser_dir}/${script}" "$<TARGET_FILE:fuselab>" "${PROJECT_SOURCE_DIR}" ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "web;browser${label_sep}${label}" TIMEOUT ${timeout}
    ENVIRONMENT "DISPLAY=;PYTHONDONTWRITEBYTECODE=1" RUN_SERIAL TRUE)
endfunction()
# Start, 8 s of ArrowUp and 1 s of ArrowLeft, Finish: the try's files, its distance, learn, replay,
# the weights and validation tables, the robot's colour where its pose is drawn
fuselab_browser_test(browser_teach teach_test.py 900 "")
# the key ramps, Shift, Space, W A S D, the on-screen stick, a gamepad, the stick the server applies,
# a watcher, Discard, Quit
fuselab_browser_test(browser_page page_test.py 300 "")
# fuselab teach --camera: the camera messages' PNG in the page's inset
fuselab_browser_test(browser_camera camera_test.py 300 "")
# A person-like teacher (pure pursuit by key events) teaches scenario 1's narrow and wide and
# scenario 2's traverse and avoid; every validation as the experiment expects. About 6 min; also
# labelled `teacher`, so `ctest -L browser -LE teacher` runs the two short ones.
fuselab_browser_test(browser_teacher teacher_test.py 2400 teacher)
# fuselab view: a demo folder laid out as a teach try (the slider's pose is trajectory.csv's row) and a
# one-repetition paper run (a validation cell plays its unit's path_m); the token, Host, Origin and
# traversal rules. About 1 min.
fuselab_browser_test(browser_view view_test.py 600 "")
# fuselab bench --teach --json --presses 3 and its text output: the report's shape, not its timings
fuselab_browser_test(browser_bench_teach bench_teach_test.py 300 "")
