# coupled: airgrain-cell, the coarse model of the vibrated cell (dry DEM for now; the LES air
# comes with the air-coupling issue).
add_library(airgrain_cell STATIC
  air_checkpoint.cc
  air_coupling.cc
  air_output.cc
  air_parameters.cc
  air_pressure_poisson.cc
  air_solver.cc
  bed_voids.cc
  cell_parameters.cc
  cell_run.cc
  cell_scene.cc
  front_view.cc)
target_link_libraries(airgrain_cell PUBLIC airgrain_granular airgrain_analysis)

add_executable(airgrain-cell main.cc)
target_link_libraries(airgrain-cell PRIVATE airgrain_cell)

# what accuracy costs in time (issue #4): the shaken column at several fidelities
add_executable(airgrain-air-study air_study.cc)
target_link_libraries(airgrain-air-study PRIVATE airgrain_cell airgrain_analysis)
