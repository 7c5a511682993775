// NeighbourIndex, the nearest plugin's search (its source compiled in: the
// plugin exports only its entry point): trees and scans find the same
// neighbours, ties included, however the memory grew; the distance is
// bitwise the Eigen expression v0.1 used.
#include <catch2/catch.hpp>

#include <vector>

#include "../../plugins/nearest/neighbour_index.hpp"
#include "ebnn/random.hpp"

using namespace ebnn;
using nearest::Neighbours;
using nearest::NeighbourIndex;
using nearest::SearchPolicy;
using Mode = SearchPolicy::Mode;

namespace {

// v0.1's search, kept as the reference: one pass in storage order, strict
// comparisons, so the earlier stored point wins a tie.
std::vector<Index> reference(const Matrix& X, ConstVectorRef x, const Vector& w, Index K) {
    std::vector<double> d2;
    std::vector<Index> idx;
    for (Index i = 0; i < X.cols(); ++i) {
        const double dd = ((x - X.col(i)).array().square() * w.array()).sum();
        std::size_t pos;
        if (static_cast<Index>(idx.size()) < K) pos = idx.size(), idx.push_back(i), d2.push_back(dd);
        else if (dd < d2.back()) pos = idx.size() - 1;
        else continue;
        for (; pos > 0 && d2[pos - 1] > dd; --pos) d2[pos] = d2[pos - 1], idx[pos] = idx[pos - 1];
        d2[pos] = dd, idx[pos] = i;
    }
    return idx;
}

std::vector<Index> found(const NeighbourIndex& index, ConstVectorRef x, Index K) {
    Neighbours out;
    index.search(x, K, out);
    std::vector<Index> idx;
    for (Index k = 0; k < out.size(); ++k) idx.push_back(out.index(k));
    return idx;
}

// Points on a coarse grid (many exact ties, duplicates included), d dims.
Matrix grid_points(Rng& rng, Index d, Index n) {
    Matrix X(d, n);
    for (Index i = 0; i < X.size(); ++i) X.data()[i] = static_cast<double>(static_cast<int>(rng.uniform(0.0, 5.0)));
    return X;
}

}  // namespace

TEST_CASE("neighbour index: the distance sums as Eigen does, bitwise") {
    // Holds for Eigen's two-double packets (SSE2, the x86-64 default); with
    // wider packets (-mavx) Eigen sums in another order and v0.1's results
    // would differ anyway.
    if (Eigen::internal::packet_traits<double>::size != 2) {
        WARN("Eigen packets of " << Eigen::internal::packet_traits<double>::size << " doubles: not compared");
        return;
    }
    Rng rng(11);
    for (Index d = 1; d <= 50; ++d) {
        Matrix X(d, 40);
        for (Index i = 0; i < X.size(); ++i) X.data()[i] = rng.uniform(-3.0, 3.0);
        Vector w(d), x(d);
        for (Index j = 0; j < d; ++j) w[j] = rng.uniform(0.1, 4.0), x[j] = rng.uniform(-3.0, 3.0);
        for (Index i = 0; i < X.cols(); ++i) {
            const ConstVectorRef xr = x;
            const double eigen = ((xr - X.col(i)).array().square() * w.array()).sum();
            REQUIRE(nearest::scaled_distance2(x.data(), X.col(i).data(), w.data(), d) == eigen);
        }
    }
}

TEST_CASE("neighbour index: trees and scans find v0.1's neighbours, ties to the earlier point") {
    Rng rng(5);
    for (const Index d : {2, 4, 12, 46}) {
        const Matrix X = grid_points(rng, d, 700);
        Vector w = Vector::Ones(d);
        w[0] = 0.25;
        for (const Mode mode : {Mode::tree, Mode::scan, Mode::automatic}) {
            NeighbourIndex index(w, SearchPolicy{mode});
            index.assign(X, 0);
            for (int q = 0; q < 60; ++q) {
                Vector x(d);
                for (Index j = 0; j < d; ++j) x[j] = static_cast<double>(static_cast<int>(rng.uniform(0.0, 10.0))) / 2;
                for (const Index K : {1, 3, 8}) {
                    INFO("d = " << d << ", mode " << static_cast<int>(mode) << ", K = " << K);
                    REQUIRE(found(index, x, K) == reference(X, x, w, K));
                }
            }
        }
    }
}

TEST_CASE("neighbour index: a memory grown by appends answers as one indexed at once") {
    // Replay refits with the old inputs plus the new episode's: the index
    // adds them (a second tree, merged when large). Grow in uneven steps and
    // compare with the reference after every step.
    Rng rng(8);
    const Index d = 4;
    const Matrix all = grid_points(rng, d, 900);
    const Vector w = Vector::Ones(d);
    NeighbourIndex index(w, SearchPolicy{Mode::tree, 0});
    Matrix X(d, 0);
    Index n = 0;
    for (const Index step : {1, 5, 60, 3, 100, 7, 250, 1, 473}) {
        const Index keep = n;
        n += step;
        X = all.leftCols(n);
        index.assign(X, keep);
        for (int q = 0; q < 20; ++q) {
            const Vector x = all.col(static_cast<Index>(rng.uniform(0.0, 899.0))) + Vector::Constant(d, 0.5);
            REQUIRE(found(index, x, 3) == reference(X, x, w, 3));
        }
    }
    SECTION("and after a change of old points, by rebuilding") {
        X.col(2) = Vector::Constant(d, 9.0);
        index.assign(X, 2);
        const Vector x = Vector::Constant(d, 9.0);
        REQUIRE(found(index, x, 3) == reference(X, x, w, 3));
    }
}

TEST_CASE("neighbour index: a NaN query is answered by a scan, as v0.1 did") {
    Rng rng(3);
    const Matrix X = grid_points(rng, 4, 200);
    NeighbourIndex index(Vector::Ones(4), SearchPolicy{Mode::tree});
    index.assign(X, 0);
    Vector x = Vector::Zero(4);
    x[1] = std::numeric_limits<double>::quiet_NaN();
    CHECK(found(index, x, 3) == reference(X, x, Vector::Ones(4), 3));
}
