#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <set>
#include <stdexcept>
#include <vector>

#include "ebnn/random.hpp"

TEST_CASE("named streams are distinct and reproducible") {
    CHECK(ebnn::derive_seed(1, "env") == ebnn::derive_seed(1, "env"));
    std::set<std::uint64_t> seeds;
    for (auto root : {0ull, 1ull, 2ull})
        for (auto name : {"env", "init", "exploration", "test_starts"}) seeds.insert(ebnn::derive_seed(root, name));
    CHECK(seeds.size() == 12);
}

TEST_CASE("the generator is a fixed, platform-independent sequence") {
    ebnn::Rng a(42), b(42), c(43);
    std::vector<std::uint64_t> xs, ys;
    for (int i = 0; i < 8; ++i) xs.push_back(a.next()), ys.push_back(b.next());
    CHECK(xs == ys);
    CHECK(c.next() != xs[0]);
}

TEST_CASE("distributions have the right moments and ranges") {
    ebnn::Rng rng(1);
    const int n = 200000;
    double sum = 0, sum2 = 0, usum = 0, umin = 1, umax = 0;
    std::vector<int> counts(7, 0);
    for (int i = 0; i < n; ++i) {
        const double z = rng.normal();
        sum += z;
        sum2 += z * z;
        const double u = rng.uniform();
        umin = std::min(umin, u);
        umax = std::max(umax, u);
        usum += u;
        ++counts[rng.below(7)];
    }
    CHECK(umin >= 0.0);
    CHECK(umax < 1.0);
    CHECK(sum / n == Approx(0.0).margin(0.01));
    CHECK(sum2 / n == Approx(1.0).margin(0.02));
    CHECK(usum / n == Approx(0.5).margin(0.005));
    for (int c : counts) CHECK(c == Approx(n / 7.0).epsilon(0.03));
}

TEST_CASE("shuffle is a seeded permutation") {
    std::vector<int> v(50);
    std::iota(v.begin(), v.end(), 0);
    auto w = v;
    ebnn::Rng(9).shuffle(v.begin(), v.end());
    ebnn::Rng(9).shuffle(w.begin(), w.end());
    CHECK(v == w);
    CHECK(!std::is_sorted(v.begin(), v.end()));
    std::sort(v.begin(), v.end());
    for (int i = 0; i < 50; ++i) CHECK(v[static_cast<std::size_t>(i)] == i);
}

TEST_CASE("below(0) throws instead of dividing by zero") {
    ebnn::Rng rng(5);
    CHECK_THROWS_AS(rng.below(0), std::invalid_argument);
    CHECK(rng.below(1) == 0);  // still usable
}

TEST_CASE("a generator resumed from its state continues the same sequence") {
    ebnn::Rng a(77);
    for (int i = 0; i < 5; ++i) a.next();
    ebnn::Rng b = ebnn::Rng::from_state(a.state());
    for (int i = 0; i < 8; ++i) CHECK(a.next() == b.next());
    CHECK_THROWS_AS(ebnn::Rng::from_state({0, 0, 0, 0}), std::invalid_argument);
}
