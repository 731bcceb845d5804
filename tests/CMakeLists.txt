find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(uamc_catch_main STATIC catch_main.cpp)
target_link_libraries(uamc_catch_main PUBLIC Catch2::Catch2)
target_include_directories(uamc_catch_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# uamc_add_test(NAME src... LIBS libs...): one Catch2 executable, one ctest test per TEST_CASE.
function(uamc_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE uamc_catch_main uamc_warnings ${T_LIBS})
  target_compile_definitions(${name} PRIVATE UAMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             UAMC_BINARY_DIR="${PROJECT_BINARY_DIR}")
  catch_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES TIMEOUT 300)
endfunction()

foreach(layer common reference control plant sensing storage config sim campaign tune cli analysis)
  # UAMC_ONLY_LAYERS (developer convenience): configure only these layers.
  if(DEFINED UAMC_ONLY_LAYERS AND NOT layer IN_LIST UAMC_ONLY_LAYERS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
