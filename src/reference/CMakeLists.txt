add_library(uamc_reference STATIC reference.cpp)
target_link_libraries(uamc_reference PUBLIC uamc_common PRIVATE uamc_warnings)
