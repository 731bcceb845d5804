# The steppers (one layer above common): fixed-step RK4, the error-controlled Dormand–Prince
# 5(4) and ARK4(3)6L[2]SA pairs and the adaptive-step driver they share. They know nothing of
# the plant or the controller: a state is a vector, a right-hand side a callable.
add_library(uamc_integrate STATIC adaptive_driver.cpp)
target_link_libraries(uamc_integrate PUBLIC uamc_common PRIVATE uamc_warnings)
