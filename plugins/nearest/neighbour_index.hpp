#pragma once
// The k nearest stored points of a query, exactly: nanoflann's k-d trees
// (Blanco & Rai, https://github.com/jlblancoc/nanoflann) where they measure
// faster, a linear scan elsewhere (few points, or many dimensions:
// bench/nearest_search_bench.cpp). Points appended to the memory go into a
// second, small tree instead of a rebuild of the whole index.
//
// Both paths give the same answer: the K smallest (distance, index) pairs,
// ties broken towards the earlier stored point, with distances computed by
// one function (scaled_distance2), so results never depend on the path, the
// tree's shape or the order points were added in.
#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

#include "ebnn/types.hpp"

namespace ebnn::nearest {

/// d(x, p)^2 = sum_j (x_j - p_j)^2 w_j with w_j = 1 / scale_j^2: the one
/// definition. Summed in the order of Eigen's vectorised sum with two-double
/// packets (two pairs of running sums, then the pairs, then the odd last
/// term), so it gives bitwise what `((x - p).array().square() *
/// w.array()).sum()` gave in v0.1 with SSE2, at a fraction of the cost for a
/// few dimensions (tests/nearest: "the distance sums as Eigen does").
inline double scaled_distance2(const double* x, const double* p, const double* w, Index d) {
    auto term = [&](Index j) {
        const double u = x[j] - p[j];
        return u * u * w[j];
    };
    if (d < 2) return d == 1 ? term(0) : 0.0;
    const Index pairs = d / 2 * 2, quads = d / 4 * 4;
    double a0 = term(0), a1 = term(1);
    if (pairs > 2) {
        double b0 = term(2), b1 = term(3);
        for (Index j = 4; j < quads; j += 4) a0 += term(j), a1 += term(j + 1), b0 += term(j + 2), b1 += term(j + 3);
        a0 += b0, a1 += b1;
        if (pairs > quads) a0 += term(quads), a1 += term(quads + 1);
    }
    double sum = a0 + a1;
    for (Index j = pairs; j < d; ++j) sum += term(j);
    return sum;
}

/// The K best (distance^2, index) pairs seen so far, sorted. Also nanoflann's
/// result-set interface: worstDist() is a little above the K-th distance so
/// that the tree offers points at exactly that distance too (their index
/// decides), and prunes nothing its bounding-box rounding could wrongly cut.
class Neighbours {
public:
    using DistanceType = double;      // nanoflann's result-set types
    using IndexType = std::size_t;

    void reset(Index k);
    Index size() const { return count_; }
    double dist2(Index k) const { return dist2_[static_cast<std::size_t>(k)]; }
    Index index(Index k) const { return index_[static_cast<std::size_t>(k)]; }

    bool addPoint(double dist2, std::size_t index) {  // nanoflann's name
        offer(dist2, static_cast<Index>(index));
        return true;
    }
    void offer(double dist2, Index index);
    double worstDist() const { return worst_; }
    bool full() const { return count_ == capacity_; }

private:
    std::vector<double> dist2_;
    std::vector<Index> index_;
    Index capacity_ = 0, count_ = 0;
    double worst_ = std::numeric_limits<double>::infinity();
};

/// When trees are used (measured with bench/nearest_search_bench.cpp,
/// numbers in bench/README.md). In few dimensions a tree always pays from
/// `min_tree_points` on. In more, it depends on the data (its intrinsic
/// dimension, not the number of inputs): a tree is built, a few probe
/// queries count how many distances it evaluates, and it is kept only if
/// that is under 60% of a scan's. The choice never changes a result.
struct SearchPolicy {
    enum class Mode { automatic, tree, scan };
    Mode mode = Mode::automatic;
    Index min_tree_points = 64;
    Index probe_above_dims = 8;
    std::size_t leaf_size = 8;
    Index rebuild_up_to = 4096;  ///< memories up to this size get one tree, rebuilt when they grow
};

class NeighbourIndex {
public:
    explicit NeighbourIndex(Vector inv_scale2, SearchPolicy policy = {});
    ~NeighbourIndex();
    NeighbourIndex(const NeighbourIndex&) = delete;
    NeighbourIndex& operator=(const NeighbourIndex&) = delete;

    /// Index the columns of `points` (which must stay alive and unchanged
    /// while queried). `keep` leading columns are those indexed before, in
    /// the same places with the same values: only the rest is added.
    void assign(const Matrix& points, Index keep);

    /// The min(k, n) nearest points to x into `out`, sorted.
    void search(ConstVectorRef x, Index k, Neighbours& out) const;

    /// Offers the points from `begin` on to `out`, one by one: the scan a
    /// search makes without trees, and the NeighbourCache's look at the
    /// points appended since it last searched.
    void offer_from(ConstVectorRef x, Index begin, Neighbours& out) const;

    /// The points indexed.
    Index size() const { return points_ ? points_->cols() : 0; }

    /// Whether queries use trees (else a linear scan).
    bool uses_tree() const { return main_ != nullptr; }

    struct Tree;  // a k-d tree over a range of the columns (neighbour_index.cpp)

private:
    bool tree_pays(const Matrix& points, Index k);

    Vector inv_scale2_;
    SearchPolicy policy_;
    const Matrix* points_ = nullptr;
    std::unique_ptr<Tree> main_, recent_;
    Index scan_below_ = 0;  ///< a probe chose the scan at n_probed_ points: until the memory is this large
    Index n_probed_ = 0;
};

}  // namespace ebnn::nearest
