// Exact nearest neighbour for the kinodynamic RRT (kinorrt.cpp), an ompl::NearestNeighbors.
#pragma once

#include "karc/engine/kinorrt/layout.hpp"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighbors.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace karc::kinorrt {

namespace ob = ompl::base;

/// Exact nearest neighbour for the RRT: a balanced kd-tree over the older nodes, rebuilt as
/// the tree grows, plus a scan over the newest. Angles enter as points on the unit circle
/// (chord instead of arc length: the same for small differences, and Euclidean, so the
/// kd-tree can split on them). OMPL's GNAT is an order of magnitude slower in these joint
/// spaces. Ties go to the oldest node: deterministic.
template <class T> class KdNearest : public ompl::NearestNeighbors<T> {
public:
  explicit KdNearest(const Layout &l) : l_(l) {
    for (int k = 0; k < l.xDim; ++k)
      dim_ += l.angle[static_cast<size_t>(k)] ? 2 : 1;
  }
  bool reportsSortedResults() const override { return true; }
  void clear() override {
    items_.clear();
    coords_.clear();
    perm_.clear();
    split_.clear();
  }
  void add(const T &m) override {
    items_.push_back(m);
    coords_.resize(coords_.size() + dim_);
    load(m, &coords_[coords_.size() - dim_]);
    const size_t tail = items_.size() - perm_.size();
    if (tail > std::max<size_t>(512, 8 * static_cast<size_t>(std::sqrt(items_.size()))))
      rebuild();
  }
  bool remove(const T &m) override {
    const auto it = std::find(items_.begin(), items_.end(), m);
    if (it == items_.end())
      return false;
    const auto k = it - items_.begin();
    items_.erase(it);
    coords_.erase(coords_.begin() + k * static_cast<long>(dim_), coords_.begin() + (k + 1) * static_cast<long>(dim_));
    perm_.clear();
    split_.clear();
    return true;
  }
  T nearest(const T &m) const override {
    std::vector<double> q(dim_);
    load(m, q.data());
    Best b;
    search(q.data(), 0, perm_.size(), b);
    for (size_t n = perm_.size(); n < items_.size(); ++n)
      consider(q.data(), n, b);
    return items_[b.index];
  }
  void nearestK(const T &m, std::size_t k, std::vector<T> &nbh) const override {
    nbh.clear();
    for (const auto &[d, n] : sorted(m))
      if (nbh.size() < k)
        nbh.push_back(items_[n]);
  }
  void nearestR(const T &m, double radius, std::vector<T> &nbh) const override {
    nbh.clear();
    for (const auto &[d, n] : sorted(m))
      if (d <= radius * radius)
        nbh.push_back(items_[n]);
  }
  std::size_t size() const override { return items_.size(); }
  void list(std::vector<T> &data) const override { data = items_; }

private:
  struct Best {
    double d = kInf;
    size_t index = 0;
  };
  const double *at(size_t n) const { return &coords_[n * dim_]; }
  /// The embedded state (time left out).
  void load(const T &m, double *out) const {
    const double *v = m->state->template as<ob::RealVectorStateSpace::StateType>()->values;
    for (int k = 0; k < l_.xDim; ++k)
      if (l_.angle[static_cast<size_t>(k)]) {
        *out++ = std::cos(v[k]);
        *out++ = std::sin(v[k]);
      } else {
        *out++ = v[k];
      }
  }
  /// Squared distance, or anything >= bound once the partial sum reaches it.
  double squared(const double *x, const double *y, double bound) const {
    double s = 0.0;
    for (size_t k = 0; k < dim_ && s < bound; ++k)
      s += (x[k] - y[k]) * (x[k] - y[k]);
    return s;
  }
  void consider(const double *q, size_t n, Best &b) const {
    const double d = squared(q, at(n), b.d);
    if (d < b.d || (d == b.d && n < b.index))
      b = {d, n};
  }
  /// perm_[lo, hi) is a subtree: its median perm_[mid] splits on split_[mid].
  void search(const double *q, size_t lo, size_t hi, Best &b) const {
    if (hi - lo <= 8) {
      for (size_t k = lo; k < hi; ++k)
        consider(q, perm_[k], b);
      return;
    }
    const size_t mid = lo + (hi - lo) / 2, n = perm_[mid];
    consider(q, n, b);
    const double diff = q[split_[mid]] - at(n)[split_[mid]];
    if (diff < 0) {
      search(q, lo, mid, b);
      if (diff * diff <= b.d)
        search(q, mid + 1, hi, b);
    } else {
      search(q, mid + 1, hi, b);
      if (diff * diff <= b.d)
        search(q, lo, mid, b);
    }
  }
  void rebuild() {
    perm_.resize(items_.size());
    split_.assign(items_.size(), 0);
    for (size_t n = 0; n < perm_.size(); ++n)
      perm_[n] = n;
    build(0, perm_.size());
  }
  void build(size_t lo, size_t hi) {
    if (hi - lo <= 8)
      return;
    // Split on the component of widest spread.
    size_t dim = 0;
    double spread = -1.0;
    for (size_t k = 0; k < dim_; ++k) {
      double a = kInf, z = -kInf;
      for (size_t i = lo; i < hi; ++i) {
        a = std::min(a, at(perm_[i])[k]);
        z = std::max(z, at(perm_[i])[k]);
      }
      if (z - a > spread) {
        spread = z - a;
        dim = k;
      }
    }
    const size_t mid = lo + (hi - lo) / 2;
    std::nth_element(perm_.begin() + static_cast<long>(lo), perm_.begin() + static_cast<long>(mid),
                     perm_.begin() + static_cast<long>(hi), [&](size_t a, size_t b) {
                       const double x = at(a)[dim], y = at(b)[dim];
                       return x < y || (x == y && a < b);
                     });
    split_[mid] = dim;
    build(lo, mid);
    build(mid + 1, hi);
  }
  std::vector<std::pair<double, size_t>> sorted(const T &m) const {
    std::vector<double> q(dim_);
    load(m, q.data());
    std::vector<std::pair<double, size_t>> out;
    for (size_t n = 0; n < items_.size(); ++n)
      out.emplace_back(squared(q.data(), at(n), kInf), n);
    std::sort(out.begin(), out.end());
    return out;
  }

  const Layout &l_;
  size_t dim_ = 0; ///< embedded dimension
  std::vector<T> items_;
  std::vector<double> coords_;
  std::vector<size_t> perm_;  ///< kd-tree over the first perm_.size() items
  std::vector<size_t> split_; ///< split component per median position
};

} // namespace karc::kinorrt
