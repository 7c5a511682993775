#include "neighbour_index.hpp"

#include <nanoflann.hpp>

namespace ebnn::nearest {
namespace {

/// nanoflann's dataset interface over the columns [begin, begin + count) of
/// a matrix; the tree sees indices 0..count-1.
struct Points {
    const Matrix* X;
    const Vector* inv_scale2;
    Index begin, count;
    std::size_t* evaluations = nullptr;  ///< counted while probing (single-threaded), else null
    std::size_t kdtree_get_point_count() const { return static_cast<std::size_t>(count); }
    double kdtree_get_pt(std::size_t i, std::size_t j) const {
        return (*X)(static_cast<Index>(j), begin + static_cast<Index>(i));
    }
    template <class BBox>
    bool kdtree_get_bbox(BBox&) const {
        return false;  // nanoflann computes it
    }
};

/// The scaled metric for nanoflann. evalMetric is scaled_distance2 itself, so
/// trees and scans rank points on the same numbers.
struct ScaledL2 {
    using ElementType = double;
    using DistanceType = double;
    const Points* points;
    explicit ScaledL2(const Points& p) : points(&p) {}
    double evalMetric(const double* x, std::size_t i, std::size_t dims) const {
        if (points->evaluations) ++*points->evaluations;
        return scaled_distance2(x, points->X->col(points->begin + static_cast<Index>(i)).data(),
                                points->inv_scale2->data(), static_cast<Index>(dims));
    }
    double accum_dist(double a, double b, std::size_t j) const {
        const double t = a - b;
        return t * t * (*points->inv_scale2)[static_cast<Index>(j)];
    }
};

/// Gives a tree's local indices back their place in the whole memory.
struct Shifted {
    using DistanceType = double;
    using IndexType = std::size_t;
    Neighbours& out;
    Index begin;
    bool addPoint(double d2, std::size_t i) {
        out.offer(d2, begin + static_cast<Index>(i));
        return true;
    }
    double worstDist() const { return out.worstDist(); }
    bool full() const { return out.full(); }
};

}  // namespace

/// A static k-d tree over a range of columns.
struct NeighbourIndex::Tree {
    explicit Tree(Points p) : points(p) {}
    virtual ~Tree() = default;
    virtual void search(const double* x, Neighbours& out) const = 0;
    Index end() const { return points.begin + points.count; }
    Points points;
};

namespace {

/// A tree for inputs of DIM dimensions (-1: any): with DIM fixed, nanoflann
/// keeps the per-dimension bounds in a std::array and unrolls its loops.
template <int DIM>
struct TreeOf final : NeighbourIndex::Tree {
    using KdTree = nanoflann::KDTreeSingleIndexAdaptor<ScaledL2, Points, DIM, std::size_t>;
    KdTree tree;
    TreeOf(Points p, std::size_t leaf_size)
        : Tree(p),
          tree(static_cast<typename KdTree::Dimension>(p.X->rows()), points,
               nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size)) {}

    // nanoflann's findNeighbors, without its allocation of the bounds when
    // the dimension is not fixed.
    void search(const double* x, Neighbours& out) const override {
        typename KdTree::distance_vector_t bounds;
        if constexpr (DIM > 0) {
            bounds.fill(0.0);
            run(x, out, bounds);
        } else {
            thread_local typename KdTree::distance_vector_t scratch;
            scratch.assign(static_cast<std::size_t>(points.X->rows()), 0.0);
            run(x, out, scratch);
        }
    }
    void run(const double* x, Neighbours& out, typename KdTree::distance_vector_t& bounds) const {
        Shifted shifted{out, points.begin};
        const double lower = tree.computeInitialDistances(tree, x, bounds);
        tree.searchLevel(shifted, x, tree.root_node, lower, bounds, 1.0f);
    }
};

std::unique_ptr<NeighbourIndex::Tree> make_tree(Points p, std::size_t leaf_size) {
    switch (p.X->rows()) {
        case 1: return std::make_unique<TreeOf<1>>(p, leaf_size);
        case 2: return std::make_unique<TreeOf<2>>(p, leaf_size);
        case 3: return std::make_unique<TreeOf<3>>(p, leaf_size);
        case 4: return std::make_unique<TreeOf<4>>(p, leaf_size);
        case 5: return std::make_unique<TreeOf<5>>(p, leaf_size);
        case 6: return std::make_unique<TreeOf<6>>(p, leaf_size);
        default: return std::make_unique<TreeOf<-1>>(p, leaf_size);
    }
}

}  // namespace

void Neighbours::reset(Index k) {
    if (static_cast<Index>(dist2_.size()) < k) {
        dist2_.resize(static_cast<std::size_t>(k));
        index_.resize(static_cast<std::size_t>(k));
    }
    capacity_ = k;
    count_ = 0;
    worst_ = std::numeric_limits<double>::infinity();
}

void Neighbours::offer(double d2, Index i) {
    auto after = [&](Index pos) {  // does slot pos rank after (d2, i)?
        const auto p = static_cast<std::size_t>(pos);
        return dist2_[p] > d2 || (dist2_[p] == d2 && index_[p] > i);
    };
    Index pos;
    if (count_ < capacity_) pos = count_++;
    else if (after(capacity_ - 1)) pos = capacity_ - 1;
    else return;
    for (; pos > 0 && after(pos - 1); --pos) {
        dist2_[static_cast<std::size_t>(pos)] = dist2_[static_cast<std::size_t>(pos - 1)];
        index_[static_cast<std::size_t>(pos)] = index_[static_cast<std::size_t>(pos - 1)];
    }
    dist2_[static_cast<std::size_t>(pos)] = d2;
    index_[static_cast<std::size_t>(pos)] = i;
    if (count_ == capacity_) {
        // A relative margin far above the rounding of any distance or bound,
        // plus the smallest normal number for a K-th distance of 0.
        const double kth = dist2_[static_cast<std::size_t>(capacity_ - 1)];
        worst_ = kth + kth * 1e-9 + std::numeric_limits<double>::min();
    }
}

NeighbourIndex::NeighbourIndex(Vector inv_scale2, SearchPolicy policy)
    : inv_scale2_(std::move(inv_scale2)), policy_(policy) {}
NeighbourIndex::~NeighbourIndex() = default;

void NeighbourIndex::assign(const Matrix& points, Index keep) {
    using Mode = SearchPolicy::Mode;
    points_ = &points;
    const Index n = points.cols();
    if (keep < n_probed_) scan_below_ = n_probed_ = 0;  // the probed points changed: probe again
    if (policy_.mode == Mode::scan || (policy_.mode == Mode::automatic && (n < policy_.min_tree_points || n < scan_below_))) {
        main_.reset(), recent_.reset();
        return;
    }
    // Small memories get one tree, rebuilt (cheaper than a second descent on
    // every query). Larger ones two: `main_` over the older points, `recent_`
    // over those added since. A fit that appends rebuilds only `recent_`,
    // until it holds half as many points as `main_`; then one tree takes
    // all. Each point is thus indexed O(1) times per doubling of the memory,
    // and a query descends two trees at most.
    const bool main_kept = main_ && keep >= main_->end() && n >= keep;
    if (main_kept && n > policy_.rebuild_up_to && 2 * (n - main_->end()) <= main_->end()) {
        main_->points.X = &points;
        if (recent_ && recent_->end() == n && keep >= n) {
            recent_->points.X = &points;
            return;
        }
        recent_.reset();
        if (n > main_->end()) recent_ = make_tree(Points{&points, &inv_scale2_, main_->end(), n - main_->end()}, policy_.leaf_size);
        return;
    }
    recent_.reset();
    main_ = make_tree(Points{&points, &inv_scale2_, 0, n}, policy_.leaf_size);
    if (policy_.mode == Mode::automatic && points.rows() > policy_.probe_above_dims && !tree_pays(points, 3)) {
        main_.reset();
        n_probed_ = n;
        scan_below_ = n + n / 2;
    }
}

bool NeighbourIndex::tree_pays(const Matrix& points, Index k) {
    // Probes between stored points i and i + 1 (replay's queries are the
    // stored states and their successors).
    constexpr Index kProbes = 16;
    const Index n = points.cols();
    std::size_t evaluations = 0;
    main_->points.evaluations = &evaluations;
    Vector probe(points.rows());
    Neighbours found;
    for (Index p = 0; p < kProbes; ++p) {
        const Index i = p * (n - 1) / kProbes;
        probe = 0.5 * (points.col(i) + points.col(i + 1));
        found.reset(k);
        main_->search(probe.data(), found);
    }
    main_->points.evaluations = nullptr;
    return 5 * evaluations < static_cast<std::size_t>(3 * kProbes * n);  // under 60% of a scan's
}

void NeighbourIndex::offer_from(ConstVectorRef x, Index begin, Neighbours& out) const {
    const Index n = size(), d = x.size();
    for (Index i = begin; i < n; ++i)
        out.offer(scaled_distance2(x.data(), points_->col(i).data(), inv_scale2_.data(), d), i);
}

void NeighbourIndex::search(ConstVectorRef x, Index k, Neighbours& out) const {
    out.reset(k);
    if (!main_ || !x.allFinite()) return offer_from(x, 0, out);  // a tree cannot rank NaN; a scan keeps the old order
    main_->search(x.data(), out);
    if (recent_) recent_->search(x.data(), out);
}

}  // namespace ebnn::nearest
