# uamc_sensing: the measurement model between the plant and the controllers (noise, gyro
# bias, quantisation, transport delay, encoders). Depends on common and model only.
add_library(uamc_sensing STATIC sensors.cpp)
target_link_libraries(uamc_sensing PUBLIC uamc_common PRIVATE uamc_warnings)
