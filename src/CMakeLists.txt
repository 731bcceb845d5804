# One folder per layer, each a small library. Direction of dependencies:
#   common (+ model, header-only) <- integrate <- reference <- control   (no Bullet)
#     (integrate/: the steppers and their adaptive-step driver, over a state vector)
#     (model/reference/: the reference kinds' registry, one header-only file per kind with
#      its parameter sections and evaluation; model/scenario.h holds their sections, and
#      reference/ dispatches over them. They depend on common only)
#   integrate <- plant (Bullet)                                   (no controller)
#   common <- sensing (measurement model)                        (knows neither)
#   common <- storage (HDF5)                                     (knows neither)
#   config (yaml-cpp) -> model
#   sim -> plant, sensing, control, reference;  campaign -> sim, config, storage;  tune -> campaign
#   cli -> everything
foreach(layer common integrate reference control plant sensing storage config sim campaign tune cli)
  # UAMC_ONLY_LAYERS (developer convenience): configure only these layers.
  if(DEFINED UAMC_ONLY_LAYERS AND NOT layer IN_LIST UAMC_ONLY_LAYERS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
