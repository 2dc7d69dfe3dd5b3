#pragma once
// Bursts of dissipation and the waiting times between them (paper Sec. IV B, Fig. 9). A burst is
// a maximal run of samples with
//
//   s(t) ≥ <s> + k S,   k = 2,
//
// where S is the standard deviation of the series s (the paper's text says "of the time intervals
// between the bursts", which would make the definition circular; its threshold is read here as
// the usual mean + 2 standard deviations of the signal). s is the normalized stress σ*_zz itself,
// or its wavelet-filtered form (scale-averaged wavelet power, analysis/wavelet.h), which is how
// the paper separates burst periods from waiting times. Runs separated by fewer than `merge_gap`
// seconds count as one burst. A waiting time τ_L is the quiet interval from the end of one burst
// to the start of the next.
#include <cstddef>
#include <vector>

namespace airgrain::analysis {

struct BurstOptions {
  double threshold_sigmas = 2.0; // k
  double merge_gap = 0.0;        // s
};

struct Burst {
  std::size_t first = 0, last = 0; // sample indices, inclusive
  double t_begin = 0, t_end = 0, t_peak = 0, peak = 0;
};

struct BurstAnalysis {
  double mean = 0, std = 0, threshold = 0;
  std::vector<Burst> bursts;
  std::vector<double> waiting_times; // s
};

// t strictly increasing, same length as s, at least two samples.
BurstAnalysis find_bursts(const std::vector<double>& t, const std::vector<double>& s,
                          const BurstOptions& options = {});

} // namespace airgrain::analysis
