# The Python analysis suite (analysis/*.py) as one ctest test. Needs Debian's python3-numpy,
# -scipy, -matplotlib, -h5py and -pytest for /usr/bin/python3 (docker/install-deps.sh).
add_test(NAME analysis_pytest
         COMMAND /usr/bin/python3 -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(analysis_pytest PROPERTIES
                     ENVIRONMENT "MPLBACKEND=Agg;UAMC_BINARY_DIR=${PROJECT_BINARY_DIR}"
                     TIMEOUT 600)
