find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(uamc_catch_main STATIC catch_main.cpp)
target_link_libraries(uamc_catch_main PUBLIC Catch2::Catch2)
target_include_directories(uamc_catch_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# uamc_add_test(NAME src... LIBS libs...): one Catch2 executable, one ctest test per TEST_CASE.
# `--warn NoTests` makes a ctest test whose name matches no test case fail (exit 2) instead
# of passing with "No test cases matched"; ctest_runs_every_test_case (below) checks the
# converse, that every test case is run by some ctest test.
function(uamc_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE uamc_catch_main uamc_warnings ${T_LIBS})
  target_compile_definitions(${name} PRIVATE UAMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             UAMC_BINARY_DIR="${PROJECT_BINARY_DIR}")
  catch_discover_tests(${name} TEST_PREFIX "${name}: " EXTRA_ARGS --warn NoTests
                       PROPERTIES TIMEOUT 300)
endfunction()

# The layers of src/layers.txt (UAMC_LAYERS, set by src/CMakeLists.txt), then the Python analysis.
foreach(layer IN LISTS UAMC_LAYERS ITEMS analysis)
  # UAMC_ONLY_LAYERS (developer convenience): configure only these layers.
  if(DEFINED UAMC_ONLY_LAYERS AND NOT layer IN_LIST UAMC_ONLY_LAYERS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# ctest_runs_every_test_case: every Catch2 executable (every executable linking
# uamc_catch_main, however it was added) is asked for its test cases and each ctest test for
# the cases it runs; the test fails naming any case no ctest test runs and any ctest test
# that runs none (catch_discover_tests splits a test case name at ';', for one). The same for
# the pytest suites when they are configured. The list of executables is written once every
# directory is configured (deferred to the end of the top-level directory).
function(uamc_collect_catch_executables dir out)
  set(found)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    get_target_property(libs ${t} LINK_LIBRARIES)
    if(type STREQUAL "EXECUTABLE" AND "uamc_catch_main" IN_LIST libs)
      string(APPEND found "$<TARGET_FILE:${t}>\n")
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d IN LISTS subdirs)
    uamc_collect_catch_executables(${d} sub)
    string(APPEND found "${sub}")
  endforeach()
  set(${out} "${found}" PARENT_SCOPE)
endfunction()
function(uamc_write_catch_executables)
  uamc_collect_catch_executables(${PROJECT_SOURCE_DIR} content)
  file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/tests/catch_executables.txt CONTENT "${content}")
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL uamc_write_catch_executables)

set(_coverage_args --ctest ${CMAKE_CTEST_COMMAND} --build-dir ${PROJECT_BINARY_DIR}
                   --catch-executables ${PROJECT_BINARY_DIR}/tests/catch_executables.txt)
if(NOT DEFINED UAMC_ONLY_LAYERS OR analysis IN_LIST UAMC_ONLY_LAYERS)
  list(APPEND _coverage_args --pytest-root ${CMAKE_CURRENT_SOURCE_DIR} --source-dir ${PROJECT_SOURCE_DIR})
endif()
add_test(NAME ctest_runs_every_test_case
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_test_coverage.py ${_coverage_args})
set_tests_properties(ctest_runs_every_test_case PROPERTIES TIMEOUT 300)

# The layering of src/layers.txt: no include from a lower layer to a higher one; and the
# check itself fails on a planted upward include.
add_test(NAME layering_no_upward_include
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py --src ${PROJECT_SOURCE_DIR}/src)
add_test(NAME layering_check_fails_on_an_upward_include
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py --self-test)

# The documentation's relative links and anchors resolve, and it speaks of the tool only.
add_test(NAME docs_links_resolve
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_links.py --root ${PROJECT_SOURCE_DIR})
