# granular: the particle/contact library shared by every simulator.
add_library(airgrain_granular STATIC
  contact_network.cc
  dem_state_io.cc
  dem_system.cc
  dump_io.cc
  fill.cc
  neighbor_list.cc
  pair_rolling_springs.cc
  particles.cc
  spatial_sort.cc
  periodic.cc
  restitution.cc
  time_step.cc)
target_link_libraries(airgrain_granular PUBLIC airgrain_core)
if(AIRGRAIN_WITH_OPENMP)
  target_link_libraries(airgrain_granular PUBLIC OpenMP::OpenMP_CXX)
endif()
