uamc_add_test(test_storage
  SOURCES test_h5file.cpp test_series_writer.cpp test_trial_table.cpp test_append_table.cpp test_row_array.cpp test_crash.cpp
  LIBS uamc_storage)
# The tests inspect chunk addresses and filters through the HDF5 C API directly.
if(TARGET hdf5::hdf5)
  target_link_libraries(test_storage PRIVATE hdf5::hdf5)
else()
  target_include_directories(test_storage SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(test_storage PRIVATE ${HDF5_C_LIBRARIES})
endif()
find_program(UAMC_H5DUMP h5dump)
if(UAMC_H5DUMP)
  target_compile_definitions(test_storage PRIVATE UAMC_H5DUMP="${UAMC_H5DUMP}")
endif()
