# The layers, lowest first, and what each may include: src/layers.txt (the one place the
# order is written; tests/check_layering.py checks the includes against it).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/layers.txt _uamc_layer_lines REGEX "^[a-z_]+:")
set(UAMC_LAYERS)
foreach(line IN LISTS _uamc_layer_lines)
  string(REGEX REPLACE ":.*" "" layer "${line}")
  list(APPEND UAMC_LAYERS ${layer})
endforeach()
set(UAMC_LAYERS ${UAMC_LAYERS} PARENT_SCOPE)
foreach(layer IN LISTS UAMC_LAYERS)
  # UAMC_ONLY_LAYERS (developer convenience): configure only these layers.
  if(DEFINED UAMC_ONLY_LAYERS AND NOT layer IN_LIST UAMC_ONLY_LAYERS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
