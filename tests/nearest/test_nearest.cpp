// The nearest approximator through the plugin registry: Taylor prediction,
// plain nearest neighbour at alpha = 0, exact derivatives (k = 1 and k > 1,
// weights included) against finite differences, the benefit of slopes,
// exact save/load, refusal of corrupt payloads, thread safety, and the
// project-wide conformance checks.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <thread>
#include <vector>

#include "ebnn/conformance.hpp"
#include "ebnn/error.hpp"
#include "ebnn/finite_difference.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"

using nlohmann::json;
using Catch::Matchers::Contains;

namespace {

ebnn::PluginRegistry& registry() {
    static ebnn::PluginRegistry r;
    return r;
}

std::shared_ptr<ebnn::Approximator> make(ebnn::Index in, ebnn::Index out, json params = json::object()) {
    return registry().create_approximator("nearest", ebnn::ApproximatorSpec{in, out, params, 7});
}

ebnn::Matrix uniform(ebnn::Rng& rng, ebnn::Index rows, ebnn::Index cols, double lo = -1, double hi = 1) {
    ebnn::Matrix m(rows, cols);
    for (ebnn::Index j = 0; j < cols; ++j)
        for (ebnn::Index i = 0; i < rows; ++i) m(i, j) = rng.uniform(lo, hi);
    return m;
}

/// n points of an arbitrary (inconsistent) field of values and slopes.
ebnn::TrainingSet field_data(ebnn::Rng& rng, ebnn::Index in, ebnn::Index out, ebnn::Index n, double alpha = 1.0) {
    ebnn::TrainingSet data;
    data.inputs = uniform(rng, in, n);
    data.targets = uniform(rng, out, n);
    data.allocate_slopes();
    data.slopes = uniform(rng, out * in, n, -2, 2);
    data.slope_weights.setConstant(alpha);
    return data;
}

/// Scaled distances from x to every stored input, sorted.
std::vector<double> sorted_distances(const ebnn::Matrix& X, const ebnn::Vector& x, const ebnn::Vector& scale) {
    std::vector<double> d;
    for (ebnn::Index i = 0; i < X.cols(); ++i)
        d.push_back(((x - X.col(i)).array() / scale.array()).matrix().norm());
    std::sort(d.begin(), d.end());
    return d;
}

const std::vector<json>& derivative_configs() {
    static const std::vector<json> configs{
        {{"neighbors", 1}},
        {{"neighbors", 3}, {"weighting", "inverse_distance"}},
        {{"neighbors", 4}, {"weighting", "inverse_distance"}, {"distance_power", 2.0}},
        {{"neighbors", 3}, {"weighting", "inverse_distance"}, {"input_scale", {0.5, 2.0, 1.0}}},
        {{"neighbors", 5}, {"weighting", "none"}},
    };
    return configs;
}

// derivative_configs() and two with a prior (not exact for linear functions: the prior bends them).
std::vector<json> derivative_configs_with_prior() {
    auto configs = derivative_configs();
    configs.push_back({{"neighbors", 1}, {"prior_radius", 0.3}, {"prior_value", 0.7}});
    configs.push_back({{"neighbors", 3}, {"prior_radius", 0.2}, {"prior_value", -0.4}, {"input_scale", {0.5, 2.0, 1.0}}});
    return configs;
}

}  // namespace

TEST_CASE("nearest: an empty memory predicts zero with zero slope") {
    auto model = make(3, 2);
    CHECK(model->supports_slopes());
    const ebnn::Vector x = ebnn::Vector::Constant(3, 0.3);
    CHECK(model->predict(x).isZero(0));
    CHECK(model->jacobian_at(x).isZero(0));
}

TEST_CASE("nearest: with a prior, predictions tend to prior_value away from the memory") {
    auto model = make(2, 1, {{"neighbors", 1}, {"prior_radius", 0.1}, {"prior_value", 0.5}});
    const ebnn::Vector origin = ebnn::Vector::Zero(2);
    CHECK(model->predict(origin)[0] == 0.5);  // empty memory
    ebnn::TrainingSet data;
    data.inputs = ebnn::Matrix::Zero(2, 1);
    data.targets = ebnn::Matrix::Constant(1, 1, -1.0);
    model->fit(data);
    CHECK(model->predict(origin)[0] == -1.0);  // on the stored point: the memory alone
    const ebnn::Vector one_radius = (ebnn::Vector(2) << 0.1, 0.0).finished();
    const double b = std::exp(-1.0);
    CHECK(model->predict(one_radius)[0] == Approx(b * -1.0 + (1 - b) * 0.5));
    const ebnn::Vector far = (ebnn::Vector(2) << 1.0, 1.0).finished();
    CHECK(model->predict(far)[0] == Approx(0.5));
    // Off by default: far from the memory is still the nearest point's value.
    auto plain = make(2, 1, {{"neighbors", 1}});
    plain->fit(data);
    CHECK(plain->predict(far)[0] == -1.0);
}

TEST_CASE("nearest: Taylor prediction is exact for a linear function given its slopes") {
    ebnn::Rng rng(11);
    const ebnn::Matrix A = uniform(rng, 2, 3);
    const ebnn::Vector b = uniform(rng, 2, 1);
    ebnn::TrainingSet data;
    data.inputs = uniform(rng, 3, 20);
    data.targets = (A * data.inputs).colwise() + b;
    data.allocate_slopes();
    for (ebnn::Index i = 0; i < data.size(); ++i) data.slope(i) = A;
    data.slope_weights.setOnes();
    const ebnn::Matrix probes = uniform(rng, 3, 100, -1.5, 1.5);
    const ebnn::Matrix expected = (A * probes).colwise() + b;
    for (const auto& cfg : derivative_configs()) {
        INFO(cfg.dump());
        auto model = make(3, 2, cfg);
        const auto report = model->fit(data);
        CHECK(report.value_loss < 1e-20);
        CHECK(report.slope_loss < 1e-20);
        CHECK((model->predict_many(probes) - expected).cwiseAbs().maxCoeff() < 1e-12);
        for (ebnn::Index p = 0; p < 10; ++p)
            CHECK((model->jacobian_at(probes.col(p)) - A).cwiseAbs().maxCoeff() < 1e-9);
    }
}

TEST_CASE("nearest: with alpha = 0 it is plain nearest neighbour") {
    ebnn::Rng rng(12);
    ebnn::TrainingSet data = field_data(rng, 3, 1, 40, 0.0);
    ebnn::TrainingSet no_slopes = data;
    no_slopes.slopes.resize(0, 0);
    no_slopes.slope_weights.resize(0);
    const ebnn::Matrix probes = uniform(rng, 3, 200);
    auto nn1 = make(3, 1), nn1b = make(3, 1);
    auto nn3 = make(3, 1, {{"neighbors", 3}, {"weighting", "none"}});
    nn1->fit(data);
    nn1b->fit(no_slopes);
    nn3->fit(data);
    for (ebnn::Index p = 0; p < probes.cols(); ++p) {
        std::vector<std::pair<double, ebnn::Index>> by_distance;
        for (ebnn::Index i = 0; i < data.size(); ++i)
            by_distance.emplace_back((probes.col(p) - data.inputs.col(i)).squaredNorm(), i);
        std::sort(by_distance.begin(), by_distance.end());
        const double nearest = data.targets(0, by_distance[0].second);
        double mean3 = 0.0;
        for (int k = 0; k < 3; ++k) mean3 += data.targets(0, by_distance[static_cast<std::size_t>(k)].second) / 3.0;
        REQUIRE(nn1->predict(probes.col(p))[0] == nearest);
        REQUIRE(nn1b->predict(probes.col(p))[0] == nearest);
        REQUIRE(nn3->predict(probes.col(p))[0] == Approx(mean3).epsilon(1e-14));
        REQUIRE(nn1->jacobian_at(probes.col(p)).isZero(0));
    }
}

TEST_CASE("nearest: slope_use decides how alpha weights the stored slope") {
    ebnn::Rng rng(13);
    ebnn::TrainingSet data = field_data(rng, 2, 1, 5, 0.5);
    const ebnn::Vector x0 = data.inputs.col(2);
    const ebnn::Matrix S = data.slope(2);
    auto scaled = make(2, 1), full = make(2, 1, {{"slope_use", "full"}});
    scaled->fit(data);
    full->fit(data);
    CHECK((scaled->jacobian_at(x0) - 0.5 * S).norm() < 1e-14);
    CHECK((full->jacobian_at(x0) - S).norm() < 1e-14);
    data.slope_weights.setConstant(3.0);  // alpha > 1 is capped at 1
    scaled->fit(data);
    CHECK((scaled->jacobian_at(x0) - S).norm() < 1e-14);
}

TEST_CASE("nearest: jacobian and vjp agree with finite differences away from ties") {
    ebnn::Rng rng(14);
    const ebnn::TrainingSet data = field_data(rng, 3, 2, 60);
    for (const auto& cfg : derivative_configs_with_prior()) {
        INFO(cfg.dump());
        auto model = make(3, 2, cfg);
        model->fit(data);
        const auto resolved = registry().resolve_params("nearest", cfg);
        const auto k = resolved["neighbors"].get<std::size_t>();
        ebnn::Vector scale = ebnn::Vector::Ones(3);
        if (!resolved["input_scale"].empty())
            for (int j = 0; j < 3; ++j) scale[j] = resolved["input_scale"][static_cast<std::size_t>(j)];
        int checked = 0;
        double worst_fd = 0.0, worst_vjp = 0.0;
        for (int attempt = 0; attempt < 200 && checked < 40; ++attempt) {
            const ebnn::Vector x = uniform(rng, 3, 1);
            const auto d = sorted_distances(data.inputs, x, scale);
            if (d[k] - d[k - 1] < 1e-3 || d[0] < 1e-3) continue;  // near a tie or on a stored point
            if (resolved["prior_radius"] > 0 && d[1] - d[0] < 1e-3) continue;  // the prior's nearest point ties
            ++checked;
            const ebnn::Matrix J = model->jacobian_at(x);
            worst_fd = std::max(worst_fd, ebnn::relative_error(J, ebnn::numerical_jacobian(*model, x)));
            const ebnn::Vector v = uniform(rng, 2, 1);
            worst_vjp = std::max(worst_vjp, ebnn::relative_error(model->vjp_at(x, v), J.transpose() * v));
            ebnn::Vector y(2), g(2 + 1);
            model->predict_and_vjp(x, v, y, g);
            REQUIRE(ebnn::relative_error(y, model->predict(x)) < 1e-14);
            REQUIRE(ebnn::relative_error(g, model->vjp_at(x, v)) < 1e-14);
        }
        CHECK(checked >= 30);
        CHECK(worst_fd < 1e-6);
        CHECK(worst_vjp < 1e-12);
    }
}

TEST_CASE("nearest: with k > 1 the weight derivatives matter") {
    // Dropping the weight term would leave J = sum w_k S_k = 0 here (no
    // slopes), while the blend of different values clearly varies with x.
    ebnn::Rng rng(15);
    ebnn::TrainingSet data = field_data(rng, 2, 1, 30, 0.0);
    auto model = make(2, 1, {{"neighbors", 3}});
    model->fit(data);
    const ebnn::Vector x = (ebnn::Vector(2) << 0.123, -0.211).finished();
    const ebnn::Matrix J = model->jacobian_at(x);
    CHECK(J.norm() > 1e-2);
    CHECK(ebnn::relative_error(J, ebnn::numerical_jacobian(*model, x)) < 1e-6);
}

TEST_CASE("nearest: slopes improve held-out error on a smooth function from few points") {
    ebnn::Rng rng(16);
    auto f = [](const ebnn::Vector& x) { return std::sin(2.0 * x[0]) * std::cos(x[1]) + 0.5 * x[1]; };
    auto grad = [](const ebnn::Vector& x) {
        return ebnn::Vector((ebnn::Vector(2) << 2.0 * std::cos(2.0 * x[0]) * std::cos(x[1]),
                             -std::sin(2.0 * x[0]) * std::sin(x[1]) + 0.5).finished());
    };
    ebnn::TrainingSet with;
    with.inputs = uniform(rng, 2, 12);
    with.targets.resize(1, 12);
    with.allocate_slopes();
    for (ebnn::Index i = 0; i < 12; ++i) {
        with.targets(0, i) = f(with.inputs.col(i));
        with.slopes.col(i) = grad(with.inputs.col(i));
        with.slope_weights[i] = 1.0;
    }
    ebnn::TrainingSet without = with;
    without.slope_weights.setZero();
    const ebnn::Matrix test = uniform(rng, 2, 400);
    for (const json& cfg : {json{{"neighbors", 1}}, json{{"neighbors", 3}}}) {
        INFO(cfg.dump());
        auto a = make(2, 1, cfg), b = make(2, 1, cfg);
        a->fit(without);
        b->fit(with);
        double ea = 0.0, eb = 0.0;
        for (ebnn::Index p = 0; p < test.cols(); ++p) {
            ea += std::pow(a->predict(test.col(p))[0] - f(test.col(p)), 2);
            eb += std::pow(b->predict(test.col(p))[0] - f(test.col(p)), 2);
        }
        INFO("held-out MSE values only " << ea / 400 << ", with slopes " << eb / 400);
        CHECK(eb < 0.5 * ea);
    }
}

TEST_CASE("nearest: save/load is an exact round trip") {
    ebnn::Rng rng(17);
    auto model = make(3, 2, {{"neighbors", 3}});
    model->fit(field_data(rng, 3, 2, 50, 0.7));
    std::stringstream payload;
    model->save(payload);
    auto twin = make(3, 2, {{"neighbors", 3}});
    twin->load(payload);
    const ebnn::Matrix probes = uniform(rng, 3, 50);
    CHECK(model->predict_many(probes) == twin->predict_many(probes));
    const ebnn::Vector v = uniform(rng, 2, 1);
    for (ebnn::Index p = 0; p < 10; ++p) CHECK(model->vjp_at(probes.col(p), v) == twin->vjp_at(probes.col(p), v));
    std::stringstream again;
    twin->save(again);
    CHECK(again.str() == payload.str());
}

TEST_CASE("nearest: a corrupt payload is refused and leaves the model unchanged") {
    ebnn::Rng rng(18);
    auto source = make(3, 1);
    source->fit(field_data(rng, 3, 1, 20));
    std::ostringstream out;
    source->save(out);
    const std::string good = out.str();

    auto victim = make(3, 1);
    victim->fit(field_data(rng, 3, 1, 8));
    const ebnn::Matrix probes = uniform(rng, 3, 20);
    const ebnn::Matrix before = victim->predict_many(probes);
    auto refused = [&](const std::string& bytes, const std::string& what) {
        INFO(what);
        std::istringstream in(bytes);
        CHECK_THROWS_AS(victim->load(in), ebnn::ModelFileError);
        CHECK(victim->predict_many(probes) == before);
    };
    for (std::size_t cut : {std::size_t{0}, std::size_t{3}, std::size_t{12}, std::size_t{30}, good.size() / 2,
                            good.size() - 1})
        refused(good.substr(0, cut), "cut to " + std::to_string(cut) + " bytes");
    refused(good + "x", "trailing byte");
    std::string bad = good;
    bad[0] ^= 0x5A;
    refused(bad, "bad magic");
    bad = good;
    bad[4] = 9;
    refused(bad, "unknown version");
    bad = good;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::memcpy(bad.data() + 4 + 4 + 8 + 8 + 16, &nan, sizeof nan);  // first stored input
    refused(bad, "NaN in the memory");
    bad = good;
    const std::int64_t rows = 1 << 30;
    std::memcpy(bad.data() + 4 + 4 + 8 + 8, &rows, sizeof rows);  // absurd matrix size
    refused(bad, "implausible matrix size");
    bad = good;
    const std::int64_t columns = std::int64_t{1} << 22;  // within read_matrix's default bound, beyond the payload
    std::memcpy(bad.data() + 4 + 4 + 8 + 8 + 8, &columns, sizeof columns);
    {
        std::istringstream in(bad);
        CHECK_THROWS_WITH(victim->load(in), Contains("implausible"));  // refused before it is allocated
    }
    auto other = make(2, 1);  // saved for 3 inputs
    std::istringstream in(good);
    CHECK_THROWS_WITH(other->load(in), Contains("3 -> 1"));
}

TEST_CASE("nearest: bad data and parameters are refused") {
    ebnn::Rng rng(19);
    auto model = make(3, 1);
    ebnn::TrainingSet data = field_data(rng, 2, 1, 5);
    CHECK_THROWS_AS(model->fit(data), ebnn::DimensionError);
    data = field_data(rng, 3, 1, 5);
    data.targets(0, 2) = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(model->fit(data), ebnn::NumericalError);
    CHECK_THROWS_WITH(make(3, 1, {{"input_scale", {1.0, 2.0}}}), Contains("/input_scale"));
    CHECK_THROWS_AS(make(3, 1, {{"input_scale", {1.0, 2.0}}}), ebnn::ConfigError);
    CHECK_THROWS_WITH(make(3, 1, {{"neighbors", 0}}), Contains("/neighbors"));
    CHECK_THROWS_WITH(make(3, 1, {{"weighting", "gaussian"}}), Contains("/weighting"));
}

TEST_CASE("nearest: const methods are thread-safe") {
    ebnn::Rng rng(20);
    auto model = make(4, 2, {{"neighbors", 3}});
    model->fit(field_data(rng, 4, 2, 300));
    const ebnn::Matrix probes = uniform(rng, 4, 100);
    const ebnn::Matrix V = uniform(rng, 2, 100);
    auto compute = [&] {
        ebnn::Matrix r(2 + 4, probes.cols());
        ebnn::Vector y(2), g(4);
        for (ebnn::Index p = 0; p < probes.cols(); ++p) {
            model->predict_and_vjp(probes.col(p), V.col(p), y, g);
            r.col(p) << y, g;
        }
        return r;
    };
    const ebnn::Matrix reference = compute();
    std::atomic<int> mismatches{0};
    std::vector<std::thread> pool;
    for (int t = 0; t < 4; ++t)
        pool.emplace_back([&] {
            for (int round = 0; round < 20; ++round)
                if (compute() != reference) ++mismatches;
        });
    for (auto& th : pool) th.join();
    CHECK(mismatches == 0);
}

TEST_CASE("nearest: passes the generic approximator conformance checks") {
    for (const json& cfg : {json::object(), json{{"neighbors", 3}}, json{{"neighbors", 4}, {"weighting", "none"}}}) {
        ebnn::ConformanceOptions options;
        options.params = cfg;
        const auto report = ebnn::check_approximator_plugin(registry(), "nearest", options);
        INFO(report.format());
        CHECK(report.passed());
    }
}
