# core: run-time shared by every executable (parameters, output, checkpoints, progress, timers,
# effects, images).
add_library(airgrain_core STATIC
  checkpoint_files.cc
  command_line.cc
  hdf5_file.cc
  image.cc
  json_writer.cc
  parameters.cc
  progress.cc
  run_manifest.cc
  run_directory.cc
  series_csv.cc
  signals.cc
  time_function.cc
  timers.cc
  xdmf.cc)
target_include_directories(airgrain_core SYSTEM PUBLIC ${DEAL_II_INCLUDE_DIRS})
target_link_libraries(airgrain_core PUBLIC ${DEAL_II_TARGET_RELEASE} ${AIRGRAIN_HDF5_LIBRARY} PNG::PNG
                      Threads::Threads)
target_compile_definitions(airgrain_core PUBLIC ${DEAL_II_USER_DEFINITIONS})
add_dependencies(airgrain_core airgrain_version)
