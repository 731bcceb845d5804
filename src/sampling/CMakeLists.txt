# uamc_sampling: counter-based randomness (Philox), sampling designs (random, Latin hypercube,
# Owen-scrambled Sobol, Saltelli) and parameter distributions with inertia dispersion.
# Self-contained: depends only on common (Eigen, is_physical_inertia) and Boost headers.
add_library(uamc_sampling STATIC sampling.cpp distributions.cpp)
target_include_directories(uamc_sampling PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(uamc_sampling PUBLIC uamc_common Eigen3::Eigen
                                    PRIVATE Boost::headers uamc_warnings)
