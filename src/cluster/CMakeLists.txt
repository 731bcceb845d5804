# uamc_cluster: a campaign beyond one process: shards merged into one file (merge.cpp) and the
# MPI engine (mpi_runner.h: Cluster; the mpi_*.cpp pieces), compiled only with
# -DUAMC_WITH_MPI=ON. UAMC_WITH_MPI is then defined for every target that uses this library,
# so the header's single-process stand-ins are never mixed with the MPI build.
add_library(uamc_cluster STATIC merge.cpp cluster.cpp)
target_link_libraries(uamc_cluster PUBLIC uamc_campaign PRIVATE uamc_warnings)
if(UAMC_WITH_MPI)
  target_sources(uamc_cluster PRIVATE mpi_runner.cpp mpi_comm.cpp mpi_protocol.cpp mpi_root.cpp mpi_worker.cpp mpi_stats.cpp)
  target_compile_definitions(uamc_cluster PUBLIC UAMC_WITH_MPI OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  target_link_libraries(uamc_cluster PUBLIC MPI::MPI_CXX)
else()
  target_sources(uamc_cluster PRIVATE cluster_local.cpp)
endif()
