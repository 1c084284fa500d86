// Block LDL^T with static 2x2 pairs for IPOPT's KKT systems; see kkt_solver.hpp.
#include "karc/engine/optimize/kkt/kkt_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace karc::kkt {

namespace {

/// The static order does not suit the matrix when a pivot (or a 2x2 pivot's determinant) is
/// not known to kDigits times its rounding error (it cancelled away: the matrix is singular
/// or needs another pivot order), or an entry of L exceeds kMaxGrowth times the largest
/// entry of the matrix (the growth factor of the factorisation).
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kDigits = 1e3;
constexpr double kMaxGrowth = 1e10;
/// The deadline is read once per this many supernodes, so that the clock costs little
/// beside their elimination.
constexpr int kDeadlineStride = 256;

void mergeInto(std::vector<int> &dst, const std::vector<int> &src, int skipA, int skipB) {
  std::vector<int> out;
  out.reserve(dst.size() + src.size());
  size_t i = 0, j = 0;
  while (i < dst.size() || j < src.size()) {
    int v;
    if (j == src.size() || (i < dst.size() && dst[i] < src[j]))
      v = dst[i++];
    else if (i == dst.size() || src[j] < dst[i])
      v = src[j++];
    else
      v = dst[i++], ++j;
    if (v != skipA && v != skipB)
      out.push_back(v);
  }
  dst.swap(out);
}

} // namespace

bool KktSolver::analyse(int n, long nz, const int *irn, const int *jcn, int multipliers, const Deadline &deadline) {
  if (n <= 0 || multipliers <= 0 || multipliers >= n)
    return false;
  n_ = n;
  nz_ = nz;
  const int primal = n - multipliers;
  std::vector<std::vector<int>> adj(static_cast<size_t>(n));
  for (long k = 0; k < nz; ++k) {
    const int i = irn[k] - 1, j = jcn[k] - 1;
    if (i < 0 || j < 0 || i >= n || j >= n)
      return false;
    if (i != j) {
      adj[static_cast<size_t>(i)].push_back(j);
      adj[static_cast<size_t>(j)].push_back(i);
    }
  }
  for (auto &a : adj) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  // Dense primal nodes go last: eliminating them early would fill everything.
  const size_t dense = std::max<size_t>(24, static_cast<size_t>(n) / 8);
  std::vector<char> late(static_cast<size_t>(n), 0);
  for (int v = 0; v < primal; ++v)
    late[static_cast<size_t>(v)] = adj[static_cast<size_t>(v)].size() > dense;
  // Pair each multiplier with an unpaired primal neighbour: a slack (degree 1) if it has one,
  // else the lowest-numbered (for a dynamics row that is x_{k+1}, the rows of step k-1
  // having taken x_k).
  std::vector<int> partner(static_cast<size_t>(n), -1);
  for (int mu = primal; mu < n; ++mu) {
    int best = -1;
    for (int v : adj[static_cast<size_t>(mu)]) {
      if (v >= primal || late[static_cast<size_t>(v)] || partner[static_cast<size_t>(v)] >= 0)
        continue;
      if (adj[static_cast<size_t>(v)].size() == 1) {
        best = v;
        break;
      }
      if (best < 0)
        best = v;
    }
    if (best >= 0) {
      partner[static_cast<size_t>(best)] = mu;
      partner[static_cast<size_t>(mu)] = best;
    }
  }
  // Supernodes: pairs (primal first) and single nodes.
  std::vector<int> superOf(static_cast<size_t>(n), -1);
  std::vector<std::array<int, 2>> members;
  std::vector<char> superLate;
  for (int v = 0; v < n; ++v) {
    if (superOf[static_cast<size_t>(v)] >= 0)
      continue;
    const int p = partner[static_cast<size_t>(v)];
    const int id = static_cast<int>(members.size());
    superOf[static_cast<size_t>(v)] = id;
    if (p >= 0) {
      superOf[static_cast<size_t>(p)] = id;
      members.push_back({std::min(v, p), std::max(v, p)});
    } else {
      members.push_back({v, -1});
    }
    superLate.push_back(late[static_cast<size_t>(v)]);
  }
  const int ns = static_cast<int>(members.size());
  auto weight = [&](int s) { return members[static_cast<size_t>(s)][1] >= 0 ? 2 : 1; };
  std::vector<std::vector<int>> g(static_cast<size_t>(ns));
  for (int v = 0; v < n; ++v)
    for (int u : adj[static_cast<size_t>(v)])
      if (superOf[static_cast<size_t>(u)] != superOf[static_cast<size_t>(v)])
        g[static_cast<size_t>(superOf[static_cast<size_t>(v)])].push_back(superOf[static_cast<size_t>(u)]);
  for (auto &a : g) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  // Minimum degree (weighted by node count), ties to the lowest index; dense ones last.
  std::vector<long> degree(static_cast<size_t>(ns), 0);
  auto measure = [&](int s) {
    long d = superLate[static_cast<size_t>(s)] ? static_cast<long>(4) * n : 0;
    for (int u : g[static_cast<size_t>(s)])
      d += weight(u);
    degree[static_cast<size_t>(s)] = d;
  };
  std::set<std::pair<long, int>> queue;
  for (int s = 0; s < ns; ++s) {
    measure(s);
    queue.insert({degree[static_cast<size_t>(s)], s});
  }
  std::vector<int> order;
  std::vector<std::vector<int>> pattern(static_cast<size_t>(ns));
  order.reserve(static_cast<size_t>(ns));
  std::vector<int> lateOnes;
  while (!queue.empty()) {
    if (order.size() % kDeadlineStride == 0 && deadline.expired())
      return false;
    const int pick = queue.begin()->second;
    queue.erase(queue.begin());
    order.push_back(pick);
    const std::vector<int> nb = std::move(g[static_cast<size_t>(pick)]);
    g[static_cast<size_t>(pick)].clear();
    lateOnes.clear();
    for (int u : nb)
      if (superLate[static_cast<size_t>(u)])
        lateOnes.push_back(u);
    for (int u : nb) {
      queue.erase({degree[static_cast<size_t>(u)], u});
      // Dense nodes only need their links among themselves (they come last).
      mergeInto(g[static_cast<size_t>(u)], superLate[static_cast<size_t>(u)] ? lateOnes : nb, u, pick);
      measure(u);
      queue.insert({degree[static_cast<size_t>(u)], u});
    }
    pattern[static_cast<size_t>(pick)] = nb;
  }
  // Positions, row patterns, updates and assembly lists.
  std::vector<int> posOf(static_cast<size_t>(n));
  std::vector<int> superAt(static_cast<size_t>(ns)); // super id -> index in order
  nodeAt_.assign(static_cast<size_t>(n), 0);
  supers_.assign(static_cast<size_t>(ns), {});
  int pos = 0;
  for (int idx = 0; idx < ns; ++idx) {
    const auto &mb = members[static_cast<size_t>(order[static_cast<size_t>(idx)])];
    superAt[static_cast<size_t>(order[static_cast<size_t>(idx)])] = idx;
    Super sp;
    sp.first = pos;
    sp.size = mb[1] >= 0 ? 2 : 1;
    // The primal node first: it is the pair's member with the lower node number.
    for (int c = 0; c < sp.size; ++c) {
      posOf[static_cast<size_t>(mb[static_cast<size_t>(c)])] = pos;
      nodeAt_[static_cast<size_t>(pos++)] = mb[static_cast<size_t>(c)];
    }
    supers_[static_cast<size_t>(idx)] = sp;
  }
  rows_.assign(static_cast<size_t>(ns), {});
  for (int idx = 0; idx < ns; ++idx) {
    auto &r = rows_[static_cast<size_t>(idx)];
    for (int s : pattern[static_cast<size_t>(order[static_cast<size_t>(idx)])]) {
      const Super &sp = supers_[static_cast<size_t>(superAt[static_cast<size_t>(s)])];
      for (int c = 0; c < sp.size; ++c)
        r.push_back(sp.first + c);
    }
    std::sort(r.begin(), r.end());
  }
  updates_.assign(static_cast<size_t>(ns), {});
  for (int k = 0; k < ns; ++k) {
    const auto &r = rows_[static_cast<size_t>(k)];
    for (size_t i = 0; i < r.size();) {
      const int j = superAt[static_cast<size_t>(superOf[static_cast<size_t>(nodeAt_[static_cast<size_t>(r[i])])])];
      updates_[static_cast<size_t>(j)].push_back({k, static_cast<int>(i)});
      i += static_cast<size_t>(supers_[static_cast<size_t>(j)].size);
    }
  }
  assemble_.assign(static_cast<size_t>(ns), {});
  for (long k = 0; k < nz; ++k) {
    const int pi = posOf[static_cast<size_t>(irn[k] - 1)], pj = posOf[static_cast<size_t>(jcn[k] - 1)];
    const int lo = std::min(pi, pj), hi = std::max(pi, pj);
    const int j = superAt[static_cast<size_t>(superOf[static_cast<size_t>(nodeAt_[static_cast<size_t>(lo)])])];
    assemble_[static_cast<size_t>(j)].push_back({k, lo - supers_[static_cast<size_t>(j)].first, hi});
  }
  lower_.assign(static_cast<size_t>(ns), {});
  for (int j = 0; j < ns; ++j)
    lower_[static_cast<size_t>(j)].assign(
        rows_[static_cast<size_t>(j)].size() * static_cast<size_t>(supers_[static_cast<size_t>(j)].size), 0.0);
  d_.assign(static_cast<size_t>(ns), {});
  dinv_.assign(static_cast<size_t>(ns), {});
  work_.assign(2 * static_cast<size_t>(n), 0.0);
  y_.assign(static_cast<size_t>(n), 0.0);
  return true;
}

bool KktSolver::factor(const double *a, const Deadline &deadline) {
  double amax = 1.0;
  for (long k = 0; k < nz_; ++k) {
    if (!std::isfinite(a[k]))
      return false;
    amax = std::max(amax, std::abs(a[k]));
  }
  const double growth = kMaxGrowth * amax;
  negative_ = 0;
  double *w = work_.data();
  auto refuse = [&] {
    std::fill(work_.begin(), work_.end(), 0.0);
    return false;
  };
  const int ns = static_cast<int>(supers_.size());
  for (int j = 0; j < ns; ++j) {
    if (j % kDeadlineStride == 0 && deadline.expired())
      return refuse();
    const Super &sp = supers_[static_cast<size_t>(j)];
    const int f = sp.first, s = sp.size;
    const auto &rows = rows_[static_cast<size_t>(j)];
    // Size of what was added up into each pivot-block entry (0,0), (1,0), (1,1): the
    // rounding error of the entry is about eps times that.
    double mag[3] = {0.0, 0.0, 0.0};
    auto blockEntry = [f](int row, int column) { return row == f ? 0 : 1 + column; };
    for (const Assemble &e : assemble_[static_cast<size_t>(j)]) {
      w[2 * e.row + e.column] += a[e.entry];
      if (e.row < f + s)
        mag[blockEntry(e.row, e.column)] += std::abs(a[e.entry]);
    }
    // Left-looking: w(:, J) -= L(:, K) D_K L(J, K)^T for every earlier K reaching J.
    for (const Update &u : updates_[static_cast<size_t>(j)]) {
      const Super &kp = supers_[static_cast<size_t>(u.from)];
      const auto &kr = rows_[static_cast<size_t>(u.from)];
      const double *lk = lower_[static_cast<size_t>(u.from)].data();
      const auto &dk = d_[static_cast<size_t>(u.from)];
      const int sk = kp.size;
      double v[2][2] = {{0, 0}, {0, 0}}; // v = D_K L(J, K)^T, sk x s
      for (int c = 0; c < s; ++c) {
        const double *lj = lk + static_cast<size_t>(u.offset + c) * static_cast<size_t>(sk);
        for (int a2 = 0; a2 < sk; ++a2) {
          double acc = 0.0;
          for (int b = 0; b < sk; ++b)
            acc += dk[static_cast<size_t>(2 * a2 + b)] * lj[b];
          v[a2][c] = acc;
        }
      }
      for (size_t i = static_cast<size_t>(u.offset); i < kr.size(); ++i) {
        const double *li = lk + i * static_cast<size_t>(sk);
        double *wr = w + 2 * kr[i];
        for (int c = 0; c < s; ++c) {
          double acc = li[0] * v[0][c];
          if (sk == 2)
            acc += li[1] * v[1][c];
          wr[c] -= acc;
          if (kr[i] < f + s && c <= kr[i] - f)
            mag[blockEntry(kr[i], c)] += std::abs(acc);
        }
      }
    }
    auto &d = d_[static_cast<size_t>(j)];
    auto &di = dinv_[static_cast<size_t>(j)];
    if (s == 1) {
      const double p = w[2 * f];
      if (!(std::abs(p) > kDigits * kEps * mag[0])) {
        return refuse();
      }
      d = {p, 0, 0, 0};
      di = {1.0 / p, 0, 0, 0};
      negative_ += p < 0.0;
    } else {
      const double p00 = w[2 * f], p10 = w[2 * (f + 1)], p11 = w[2 * (f + 1) + 1];
      const double det = p00 * p11 - p10 * p10;
      // First-order rounding error of det from the entries' errors.
      const double err = kEps * (std::abs(p11) * mag[0] + std::abs(p00) * mag[2] + 2.0 * std::abs(p10) * mag[1]);
      if (!(std::abs(det) > kDigits * err)) {
        return refuse();
      }
      d = {p00, p10, p10, p11};
      di = {p11 / det, -p10 / det, -p10 / det, p00 / det};
      // Eigenvalue signs of a symmetric 2x2 block.
      negative_ += det < 0.0 ? 1 : (p00 + p11 < 0.0 ? 2 : 0);
    }
    w[2 * f] = w[2 * f + 1] = 0.0;
    if (s == 2)
      w[2 * (f + 1)] = w[2 * (f + 1) + 1] = 0.0;
    double *lj = lower_[static_cast<size_t>(j)].data();
    for (size_t i = 0; i < rows.size(); ++i) {
      double *wr = w + 2 * rows[i];
      for (int c = 0; c < s; ++c) {
        double acc = 0.0;
        for (int b = 0; b < s; ++b)
          acc += wr[b] * di[static_cast<size_t>(2 * b + c)];
        if (!(std::abs(acc) < growth)) {
          return refuse();
        }
        lj[i * static_cast<size_t>(s) + static_cast<size_t>(c)] = acc;
      }
      wr[0] = wr[1] = 0.0;
    }
  }
  return true;
}

void KktSolver::solve(double *rhs) {
  double *y = y_.data();
  for (int p = 0; p < n_; ++p)
    y[p] = rhs[nodeAt_[static_cast<size_t>(p)]];
  const int ns = static_cast<int>(supers_.size());
  for (int j = 0; j < ns; ++j) {
    const Super &sp = supers_[static_cast<size_t>(j)];
    const auto &rows = rows_[static_cast<size_t>(j)];
    const double *lj = lower_[static_cast<size_t>(j)].data();
    const double y0 = y[sp.first], y1 = sp.size == 2 ? y[sp.first + 1] : 0.0;
    for (size_t i = 0; i < rows.size(); ++i)
      y[rows[i]] -= sp.size == 2 ? lj[2 * i] * y0 + lj[2 * i + 1] * y1 : lj[i] * y0;
  }
  for (int j = 0; j < ns; ++j) {
    const Super &sp = supers_[static_cast<size_t>(j)];
    const auto &di = dinv_[static_cast<size_t>(j)];
    if (sp.size == 1) {
      y[sp.first] *= di[0];
    } else {
      const double y0 = y[sp.first], y1 = y[sp.first + 1];
      y[sp.first] = di[0] * y0 + di[1] * y1;
      y[sp.first + 1] = di[2] * y0 + di[3] * y1;
    }
  }
  for (int j = ns - 1; j >= 0; --j) {
    const Super &sp = supers_[static_cast<size_t>(j)];
    const auto &rows = rows_[static_cast<size_t>(j)];
    const double *lj = lower_[static_cast<size_t>(j)].data();
    double y0 = 0.0, y1 = 0.0;
    for (size_t i = 0; i < rows.size(); ++i) {
      if (sp.size == 2) {
        y0 += lj[2 * i] * y[rows[i]];
        y1 += lj[2 * i + 1] * y[rows[i]];
      } else {
        y0 += lj[i] * y[rows[i]];
      }
    }
    y[sp.first] -= y0;
    if (sp.size == 2)
      y[sp.first + 1] -= y1;
  }
  for (int p = 0; p < n_; ++p)
    rhs[nodeAt_[static_cast<size_t>(p)]] = y[p];
}

} // namespace karc::kkt
