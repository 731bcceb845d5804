# Storage layer: HDF5 files of docs/FORMAT.md. Depends on common only (knows neither the
# plant nor the controller). HDF5 is a private dependency: no public header includes hdf5.h.
add_library(uamc_storage STATIC
  checksum.cpp
  h5file.cpp
  hdf5_detail.cpp
  file_space.cpp
  series_writer.cpp
  trial_table.cpp
  append_table.cpp
  file_header.cpp
  row_array.cpp
  output_lock.cpp)
# zlib: SeriesWriter deflates trace chunks itself, on a background thread (series_writer.h).
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
target_link_libraries(uamc_storage PUBLIC uamc_common PRIVATE uamc_warnings ZLIB::ZLIB Threads::Threads)
if(TARGET hdf5::hdf5)
  target_link_libraries(uamc_storage PRIVATE hdf5::hdf5)
else()
  target_include_directories(uamc_storage SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
  target_compile_definitions(uamc_storage PRIVATE ${HDF5_DEFINITIONS})
  target_link_libraries(uamc_storage PRIVATE ${HDF5_C_LIBRARIES})
endif()
