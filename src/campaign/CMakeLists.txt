# uamc_sampling: counter-based randomness (Philox), sampling designs (random, Latin hypercube,
# Owen-scrambled Sobol, Saltelli) and parameter distributions with inertia dispersion.
# Self-contained: depends only on common (Eigen, is_physical_inertia) and Boost headers.
add_library(uamc_sampling STATIC sampling.cpp distributions.cpp)
target_include_directories(uamc_sampling PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(uamc_sampling PUBLIC uamc_common Eigen3::Eigen
                                    PRIVATE Boost::headers uamc_warnings)

# uamc_campaign: the campaign engine and the glue between sim, config and storage
# (trace files, campaign result files, resume, replay, merge).
add_library(uamc_campaign STATIC output_file.cpp output_lock.cpp trace_file.cpp campaign.cpp campaign_keys.cpp campaign_reader.cpp campaign_resolved.cpp support_check.cpp engine.cpp result_file.cpp
                          interrupt.cpp progress.cpp runner.cpp replay.cpp check.cpp signal_gate.cpp signal_check.cpp statistics.cpp
                          merge.cpp intervals.cpp confidence_sequence.cpp censoring.cpp stat_expr.cpp sequential.cpp subset_simulation.cpp cluster.cpp verify.cpp)
target_link_libraries(uamc_campaign PUBLIC uamc_sim uamc_config uamc_storage uamc_sampling OpenMP::OpenMP_CXX
                                    PRIVATE Boost::headers uamc_warnings)
# The MPI engine (mpi_runner.h: Cluster; the mpi_*.cpp pieces): only with -DUAMC_WITH_MPI=ON; UAMC_WITH_MPI is then defined
# for every target that uses the campaign library, so the header's single-process stand-ins
# are never mixed with the MPI build.
if(UAMC_WITH_MPI)
  target_sources(uamc_campaign PRIVATE mpi_runner.cpp mpi_comm.cpp mpi_protocol.cpp mpi_root.cpp mpi_worker.cpp mpi_stats.cpp)
  target_compile_definitions(uamc_campaign PUBLIC UAMC_WITH_MPI OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  target_link_libraries(uamc_campaign PUBLIC MPI::MPI_CXX)
else()
  target_sources(uamc_campaign PRIVATE cluster_local.cpp)
endif()
