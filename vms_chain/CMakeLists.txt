# vms_chain: airgrain-chain, the fine-scale Galerkin study of a bead chain (DESIGN.md §3.6).
add_library(airgrain_chain STATIC
  axisymmetric_flow.cc
  chain_3d.cc
  chain_3d_dynamics.cc
  bead_contact.cc
  chain_dynamics.cc
  chain_parameters.cc
  chain_pictures.cc
  chain_run.cc
  cross_flow.cc
  march_checkpoint.cc
  replicated_operator.cc
  sphere_traction.cc)
# The CGAL Mesh_3 mesher of the cross-flow air in a library of its own, so that CGAL's compile
# options (-frounding-math) stay on that one file.
add_library(airgrain_chain_mesh STATIC cross_flow_mesh.cc)
target_link_libraries(airgrain_chain_mesh PUBLIC airgrain_granular)
if(TARGET CGAL::CGAL)
  target_link_libraries(airgrain_chain_mesh PRIVATE CGAL::CGAL)
endif()
target_link_libraries(airgrain_chain PUBLIC airgrain_granular airgrain_analysis airgrain_chain_mesh)

add_executable(airgrain-chain main.cc)
target_link_libraries(airgrain-chain PRIVATE airgrain_chain)
