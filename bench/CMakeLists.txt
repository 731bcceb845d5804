# Benchmarks (Google Benchmark plus a work-precision table). Speed lives here, not in tests.
add_executable(uamc_bench bench_step.cpp work_precision.cpp dopri5_prototype.cpp)
target_link_libraries(uamc_bench PRIVATE uamc_campaign benchmark::benchmark uamc_warnings)
target_compile_definitions(uamc_bench PRIVATE UAMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Optional, benchmark only: MuJoCo's bare step on the same tree (Debian's libmujoco-dev).
# Found by header and library, not by its CMake package: Debian 12's mujocoConfig.cmake
# names /usr/include/libqhull_r, which exists only with libqhull-dev, and would fail the
# configure step.
find_path(UAMC_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(UAMC_MUJOCO_LIBRARY mujoco)
if(UAMC_MUJOCO_INCLUDE_DIR AND UAMC_MUJOCO_LIBRARY)
  target_sources(uamc_bench PRIVATE mujoco_tree.cpp)
  target_include_directories(uamc_bench SYSTEM PRIVATE ${UAMC_MUJOCO_INCLUDE_DIR})
  target_link_libraries(uamc_bench PRIVATE ${UAMC_MUJOCO_LIBRARY})
  target_compile_definitions(uamc_bench PRIVATE UAMC_HAVE_MUJOCO=1)
endif()
# The stiffness analysis and step-schedule study on model (4) (bench/model4_loop.h), the
# eigenvalues of the Bullet closed loop (loop_eigenvalues), and where the trace's CPU time goes
# (trace_cost: getrusage of the simulation thread), and a free fall's invariants under each integrator.
foreach(tool stiffness_eigenvalues step_schedule_study trace_cost loop_eigenvalues free_fall_invariants)
  add_executable(uamc_${tool} ${tool}.cpp)
  target_link_libraries(uamc_${tool} PRIVATE uamc_campaign uamc_warnings)
  target_compile_definitions(uamc_${tool} PRIVATE UAMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
