configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/common/version.h @ONLY)
add_library(uamc_common STATIC math.cpp error.cpp random.cpp spline.cpp)
target_include_directories(uamc_common PUBLIC ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(uamc_common PUBLIC Eigen3::Eigen PRIVATE uamc_warnings)
