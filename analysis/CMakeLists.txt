# analysis: chains, Schulz fits, fractal dimensions, stress and viscosity, velocity distributions,
# wavelet bursts, image analysis and plots (DESIGN.md §3.7), and airgrain-analyze.
add_library(airgrain_analysis STATIC
  analyze_app.cc
  box_counting.cc
  bursts.cc
  chains.cc
  fft.cc
  green_kubo.cc
  histogram.cc
  image_analysis.cc
  linear_fit.cc
  plot.cc
  run_input.cc
  power_law.cc
  schulz_fit.cc
  snapshot.cc
  special_functions.cc
  stress_tensor.cc
  velocity_distribution.cc
  wavelet.cc)
target_link_libraries(airgrain_analysis PUBLIC airgrain_core Eigen3::Eigen)

add_executable(airgrain-analyze airgrain_analyze.cc)
target_link_libraries(airgrain-analyze PRIVATE airgrain_analysis)
