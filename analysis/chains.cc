#include "analysis/chains.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace airgrain::analysis {

namespace {
struct DisjointSets {
  std::vector<std::size_t> parent, rank;
  explicit DisjointSets(std::size_t n) : parent(n), rank(n, 0) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  std::size_t find(std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (rank[a] < rank[b]) std::swap(a, b);
    parent[b] = a;
    if (rank[a] == rank[b]) ++rank[a];
  }
};

// Pairs with surface gap ≤ tol, by a hashed cell list of side 2 r_max + tol.
void bond_near_pairs(const Snapshot& s, double tol, DisjointSets& sets) {
  const std::size_t n = s.size();
  if (n < 2) return;
  double r_max = 0;
  for (double r : s.radius) r_max = std::max(r_max, r);
  const double cell = 2 * r_max + tol;
  if (!(cell > 0)) return;
  auto key = [](long long i, long long j, long long k) {
    return (std::uint64_t(i & 0x1fffff) << 42) | (std::uint64_t(j & 0x1fffff) << 21) |
           std::uint64_t(k & 0x1fffff);
  };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
  std::vector<std::array<long long, 3>> ci(n);
  for (std::size_t a = 0; a < n; ++a) {
    for (int d = 0; d < 3; ++d) ci[a][d] = (long long)std::floor(s.position[a][d] / cell);
    cells[key(ci[a][0], ci[a][1], ci[a][2])].push_back(a);
  }
  for (std::size_t a = 0; a < n; ++a)
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find(key(ci[a][0] + dx, ci[a][1] + dy, ci[a][2] + dz));
          if (it == cells.end()) continue;
          for (std::size_t b : it->second) {
            if (b <= a) continue;
            const double gap = norm(s.position[a] - s.position[b]) - s.radius[a] - s.radius[b];
            if (gap <= tol) sets.unite(a, b);
          }
        }
}
} // namespace

std::vector<std::size_t> Chains::sizes() const {
  std::vector<std::size_t> out;
  for (const auto& m : members) out.push_back(m.size());
  return out;
}

Chains find_chains(const Snapshot& s, const ChainCriteria& c) {
  const std::size_t n = s.size();
  DisjointSets sets(n);
  if (s.has_contacts)
    for (const Contact& k : s.contacts.contacts) {
      if (k.id_j < 0) continue; // wall
      if (c.not_sliding && k.sliding) continue;
      if (k.age < c.min_contact_age) continue;
      const auto a = s.row.find(k.id_i), b = s.row.find(k.id_j);
      if (a == s.row.end() || b == s.row.end())
        throw std::invalid_argument("find_chains: contact names a grain id not in the snapshot");
      sets.unite(a->second, b->second);
    }
  // A tolerance pair has age 0 and no sliding: it passes unless an age is required.
  if (c.touch_tolerance > 0 && !(c.min_contact_age > 0))
    bond_near_pairs(s, c.touch_tolerance, sets);
  Chains out;
  out.n_grains = n;
  out.chain_of.assign(n, 0);
  std::unordered_map<std::size_t, std::size_t> root_to_chain;
  for (std::size_t a = 0; a < n; ++a) {
    const std::size_t r = sets.find(a);
    auto [it, fresh] = root_to_chain.emplace(r, out.members.size());
    if (fresh) out.members.emplace_back();
    out.members[it->second].push_back(a);
  }
  std::stable_sort(out.members.begin(), out.members.end(),
                   [](const auto& x, const auto& y) { return x.size() > y.size(); });
  for (std::size_t k = 0; k < out.members.size(); ++k)
    for (std::size_t a : out.members[k]) out.chain_of[a] = k;
  return out;
}

ChainSizeDistribution chain_size_distribution(const Chains& chains) {
  std::vector<std::size_t> sizes = chains.sizes();
  std::sort(sizes.begin(), sizes.end());
  ChainSizeDistribution d;
  for (std::size_t i : sizes) {
    if (d.size.empty() || d.size.back() != i) {
      d.size.push_back(i);
      d.n_chains.push_back(0);
    }
    ++d.n_chains.back();
  }
  for (std::size_t k = 0; k < d.size.size(); ++k)
    d.bead_probability.push_back(double(d.size[k] * d.n_chains[k]) / double(chains.n_grains));
  return d;
}

std::vector<ChainShape> chain_shapes(const Chains& chains, const Snapshot& s, double density) {
  const std::vector<double> m = s.masses(density);
  std::vector<ChainShape> out;
  for (const auto& members : chains.members) {
    ChainShape c;
    c.size = members.size();
    for (std::size_t a : members) {
      c.mass += m[a];
      c.centre += s.position[a];
    }
    c.centre = c.centre / double(members.size());
    double r2 = 0;
    for (std::size_t a : members) r2 += norm2(s.position[a] - c.centre);
    c.radius_of_gyration = std::sqrt(r2 / double(members.size()));
    out.push_back(c);
  }
  return out;
}

LinearFit mass_size_fit(const std::vector<ChainShape>& shapes, std::size_t min_size) {
  std::vector<double> x, y;
  for (const ChainShape& c : shapes)
    if (c.size >= std::max<std::size_t>(2, min_size) && c.radius_of_gyration > 0) {
      x.push_back(std::log(c.radius_of_gyration));
      y.push_back(std::log(c.mass));
    }
  return fit_line(x, y);
}

} // namespace airgrain::analysis
