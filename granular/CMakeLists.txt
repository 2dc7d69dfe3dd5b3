# granular: the particle/contact library shared by every simulator.
add_library(airgrain_granular STATIC
  dem_system.cc
  neighbor_list.cc
  particles.cc
  periodic.cc)
target_link_libraries(airgrain_granular PUBLIC airgrain_core)
if(AIRGRAIN_WITH_OPENMP)
  target_link_libraries(airgrain_granular PUBLIC OpenMP::OpenMP_CXX)
endif()
