// The nearest plugin's neighbour cache: for queries asked before, the answer
// of a full search (same indices, same distances bit for bit) while the
// memory grows, after old points change, and for k above the memory size.
#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "../../plugins/nearest/neighbour_cache.hpp"
#include "ebnn/random.hpp"

using namespace ebnn;
using nearest::NeighbourCache;

namespace {

using Answer = std::vector<std::pair<double, Index>>;

Answer answer_of(const nearest::Neighbours& found) {
    Answer a;
    for (Index k = 0; k < found.size(); ++k) a.emplace_back(found.dist2(k), found.index(k));
    return a;
}

// A memory on a coarse grid (many exact ties and duplicates), and queries
// like replay's: stored points, asked again after every change, plus
// points off the grid.
struct Replay {
    static constexpr Index d = 4;
    Rng rng{11};
    Matrix all{d, 600};
    Vector w = Vector::Ones(d);
    std::vector<Vector> queries;
    nearest::NeighbourIndex index{w, nearest::SearchPolicy{nearest::SearchPolicy::Mode::tree, 0}};
    NeighbourCache cache{d, 3};
    Matrix X{d, 0};

    Replay() {
        for (Index i = 0; i < all.size(); ++i) all.data()[i] = static_cast<double>(static_cast<int>(rng.uniform(0.0, 5.0)));
        for (int q = 0; q < 20; ++q) queries.push_back(all.col(static_cast<Index>(rng.uniform(0.0, 599.0))));
        for (int q = 0; q < 20; ++q) queries.push_back(all.col(q) + Vector::Constant(d, 0.5));
    }
    void store(const Matrix& points, Index keep) {
        X = points;
        index.assign(X, keep);
        cache.memory_changed(X.cols(), keep);
    }
    // Every query through the cache equals a full search, with k as NearestModel takes it.
    void check_every_query() {
        const Index k = std::min<Index>(3, X.cols());
        for (const auto& x : queries) {
            nearest::Neighbours cached, searched;
            cache.search(x, k, index, cached);
            index.search(x, k, searched);
            REQUIRE(answer_of(cached) == answer_of(searched));
        }
    }
};

}  // namespace

TEST_CASE("neighbour cache: a growing memory's answers are a full search's, bit for bit") {
    Replay r;
    Index n = 0;
    for (const Index step : {1, 1, 2, 5, 60, 3, 100, 7, 250, 1, 170}) {  // k = 1, 2, then 3
        const Index keep = n;
        n += step;
        r.store(r.all.leftCols(n), keep);
        r.check_every_query();
        r.check_every_query();  // the second time from the cache alone
    }
    CHECK(r.cache.size() == r.queries.size());

    SECTION("after old points change, the entries that saw them are dropped") {
        Matrix changed = r.X;
        changed.col(2) = Vector::Constant(Replay::d, 0.0);
        changed.col(500) = Vector::Constant(Replay::d, 4.0);
        r.store(changed, 2);
        r.check_every_query();
    }
    SECTION("a replaced memory starts an empty cache") {
        r.store(r.all.rightCols(300), 0);
        CHECK(r.cache.size() == 0);
        r.check_every_query();
    }
}

TEST_CASE("neighbour cache: queries not asked for a whole memory change are dropped") {
    Replay r;
    r.store(r.all.leftCols(100), 0);
    r.check_every_query();
    REQUIRE(r.cache.size() == r.queries.size());
    r.store(r.all.leftCols(110), 100);  // kept: asked since the last change
    CHECK(r.cache.size() == r.queries.size());
    r.store(r.all.leftCols(120), 110);  // dropped: not asked since
    CHECK(r.cache.size() == 0);
}

TEST_CASE("neighbour cache: a NaN query is a full search's and is not kept") {
    Replay r;
    r.store(r.all.leftCols(50), 0);
    Vector x = Vector::Constant(Replay::d, 1.0);
    x(1) = std::numeric_limits<double>::quiet_NaN();
    nearest::Neighbours cached, searched;
    r.cache.search(x, 3, r.index, cached);
    r.index.search(x, 3, searched);
    CHECK(answer_of(cached).size() == 3);
    for (Index k = 0; k < 3; ++k) CHECK(cached.index(k) == searched.index(k));
    CHECK(r.cache.size() == 0);
}

TEST_CASE("neighbour cache: queries asked in another order than first are still a full search's") {
    // The cache tries the entry after the last one asked first: replay's
    // order. Any other order must fall back to the key, never to a guess.
    Replay r;
    r.store(r.all.leftCols(80), 0);
    r.check_every_query();
    std::reverse(r.queries.begin(), r.queries.end());
    r.store(r.all.leftCols(90), 80);
    r.check_every_query();
    r.queries.insert(r.queries.begin() + 5, r.queries[5]);  // the same query twice in a row
    for (std::size_t i = 0; i + 7 < r.queries.size(); i += 7) std::swap(r.queries[i], r.queries[i + 7]);
    r.store(r.all.leftCols(130), 90);
    r.check_every_query();
    r.check_every_query();
}
