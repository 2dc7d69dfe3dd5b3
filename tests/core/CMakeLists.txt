# Unit tests of the core run-time library (parameters, command line, run directory, output files,
# timers, progress, prescribed motion, images, signals).
foreach(name command_line parameters run_directory series_csv hdf5_file xdmf json_writer timers
             progress time_function image signals)
  airgrain_add_test(core_${name}_test unit SOURCES ${name}_test.cc LIBS airgrain_core TIMEOUT 60)
endforeach()
