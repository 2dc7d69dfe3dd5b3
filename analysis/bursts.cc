#include "analysis/bursts.h"

#include <cmath>
#include <stdexcept>

namespace airgrain::analysis {

BurstAnalysis find_bursts(const std::vector<double>& t, const std::vector<double>& s,
                          const BurstOptions& opt) {
  if (t.size() != s.size() || s.size() < 2)
    throw std::invalid_argument("find_bursts: needs matching time and signal of ≥ 2 samples");
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1])) throw std::invalid_argument("find_bursts: time must increase");
  BurstAnalysis a;
  const double n = double(s.size());
  for (double v : s) a.mean += v;
  a.mean /= n;
  double ss = 0;
  for (double v : s) ss += (v - a.mean) * (v - a.mean);
  a.std = std::sqrt(ss / n);
  a.threshold = a.mean + opt.threshold_sigmas * a.std;
  for (std::size_t i = 0; i < s.size();) {
    if (s[i] < a.threshold) {
      ++i;
      continue;
    }
    Burst b;
    b.first = i;
    b.peak = s[i];
    b.t_peak = t[i];
    while (i < s.size() && s[i] >= a.threshold) {
      if (s[i] > b.peak) {
        b.peak = s[i];
        b.t_peak = t[i];
      }
      ++i;
    }
    b.last = i - 1;
    b.t_begin = t[b.first];
    b.t_end = t[b.last];
    if (!a.bursts.empty() && b.t_begin - a.bursts.back().t_end < opt.merge_gap) {
      Burst& prev = a.bursts.back();
      prev.last = b.last;
      prev.t_end = b.t_end;
      if (b.peak > prev.peak) {
        prev.peak = b.peak;
        prev.t_peak = b.t_peak;
      }
    } else {
      a.bursts.push_back(b);
    }
  }
  for (std::size_t k = 1; k < a.bursts.size(); ++k)
    a.waiting_times.push_back(a.bursts[k].t_begin - a.bursts[k - 1].t_end);
  return a;
}

} // namespace airgrain::analysis
