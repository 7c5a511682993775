// save/load: exact round trips; truncated, corrupted and mismatched payloads
// refused with ModelFileError, leaving the model untouched; model files too.
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <sstream>

#include "ebnn/error.hpp"
#include "ebnn/files.hpp"
#include "ebnn/model_file.hpp"
#include "mlp_helpers.hpp"

using namespace mlp_test;

namespace {

const nlohmann::json kParams = {{"hidden", {5, 4}}, {"epochs", 30}, {"hidden_activation", "tanh"}};

ebnn::TrainingSet data_with_slopes() {
    ebnn::TrainingSet d = offset_data(3, 2, 24, 13);
    d.allocate_slopes();
    ebnn::Rng rng(1);
    for (Index j = 0; j < d.size(); ++j) {
        d.slopes.col(j) = random_vector(rng, 6, -0.2, 0.2);
        d.slope_weights[j] = j % 3 == 0 ? 0.0 : 0.5;
    }
    return d;
}

Matrix probe_inputs() {
    ebnn::Rng rng(3);
    Matrix X(3, 9);
    for (Index j = 0; j < X.cols(); ++j) X.col(j) = random_vector(rng, 3, -1.0, 7.0);
    return X;
}

bool same(const Matrix& a, const Matrix& b) { return (a.array() == b.array()).all(); }

}  // namespace

TEST_CASE("mlp: save/load round-trips bit for bit") {
    auto a = make(3, 2, kParams, 1);
    a->fit(data_with_slopes());
    std::stringstream bytes;
    a->save(bytes);
    auto b = make(3, 2, kParams, 2);  // other initial weights
    const Matrix X = probe_inputs();
    REQUIRE_FALSE(same(a->predict_many(X), b->predict_many(X)));
    b->load(bytes);
    CHECK(same(a->predict_many(X), b->predict_many(X)));
    const Vector x = X.col(0), v = Vector::Constant(2, 0.7);
    CHECK(same(a->vjp_at(x, v), b->vjp_at(x, v)));
    CHECK(same(a->jacobian_at(x), b->jacobian_at(x)));
    std::stringstream again;
    b->save(again);
    CHECK(again.str() == bytes.str());
}

TEST_CASE("mlp: truncated, corrupted and mismatched payloads are refused") {
    auto a = make(3, 2, kParams, 1);
    a->fit(data_with_slopes());
    std::stringstream out;
    a->save(out);
    const std::string bytes = out.str();

    auto b = make(3, 2, kParams, 2);
    const Matrix X = probe_inputs();
    const Matrix before = b->predict_many(X);
    auto refused = [&](const std::string& payload) {
        std::istringstream in(payload);
        bool thrown = false;
        try {
            b->load(in);
        } catch (const ebnn::ModelFileError&) {
            thrown = true;
        }
        return thrown && same(b->predict_many(X), before);
    };
    for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
        CAPTURE(cut);
        CHECK(refused(bytes.substr(0, cut)));
    }
    CHECK(refused(bytes + '\0'));  // trailing bytes
    auto patched = [&](std::size_t at, const void* value, std::size_t size) {
        std::string s = bytes;
        std::memcpy(s.data() + at, value, size);
        return s;
    };
    const std::uint32_t version = 99, layers = 3;
    const std::int64_t width = 6;
    const std::uint8_t tanh_code = 2, bad_code = 7;
    CHECK(refused(patched(0, "X", 1)));                  // magic
    CHECK(refused(patched(8, &version, 4)));             // version
    CHECK(refused(patched(12, &layers, 4)));             // number of layers
    CHECK(refused(patched(16 + 8, &width, 8)));          // first hidden width
    CHECK(refused(patched(16 + 4 * 8, &bad_code, 1)));   // hidden activation
    CHECK(refused(patched(16 + 4 * 8 + 1, &tanh_code, 1)));  // output activation
    const double nan = std::numeric_limits<double>::quiet_NaN();
    constexpr std::size_t kStreams = 2 * 4 * 8;  // two generator states at the end
    CHECK(refused(patched(bytes.size() - kStreams - 8, &nan, 8)));  // a weight
    const std::string zero_state(32, '\0');
    CHECK(refused(patched(bytes.size() - 32, zero_state.data(), 32)));  // not a generator state
    const double negative = -1.0;
    const std::uint8_t bad_flag = 2;
    CHECK(refused(patched(16 + 4 * 8 + 2, &bad_flag, 1)));  // the 'fitted' flag
    // The input scale follows the input mean: header..flag, mean (16 + 24 bytes).
    CHECK(refused(patched(16 + 4 * 8 + 3 + (16 + 24) + 16, &negative, 8)));

    // Another architecture, activation or size of this object's spec.
    for (const nlohmann::json& other :
         {nlohmann::json{{"hidden", {5}}}, nlohmann::json{{"hidden", {5, 4}}},
          nlohmann::json{{"hidden", {5, 4}}, {"output_activation", "sigmoid"}}}) {
        auto c = make(3, 2, other, 2);
        std::istringstream in(bytes);
        CHECK_THROWS_AS(c->load(in), ebnn::ModelFileError);
    }
    auto wider = make(4, 2, kParams, 2);
    std::istringstream in(bytes);
    CHECK_THROWS_AS(wider->load(in), ebnn::ModelFileError);
}

TEST_CASE("mlp: model files round-trip and refuse corruption") {
    const auto dir = std::filesystem::path(EBNN_BINARY_DIR) / "test-mlp-files";
    std::filesystem::create_directories(dir);
    const auto spec = mlp_test::spec(3, 2, kParams, 1);
    auto a = registry().create_approximator("mlp", spec);
    a->fit(data_with_slopes());
    const auto path = dir / "mlp.ebnn";
    ebnn::save_model_file(path, "mlp", spec, *a);
    const auto loaded = ebnn::load_model_file(path, registry());
    const Matrix X = probe_inputs();
    CHECK(loaded.plugin_name == "mlp");
    CHECK(same(loaded.model->predict_many(X), a->predict_many(X)));

    const std::string bytes = ebnn::read_file(path);
    std::string flipped = bytes;
    flipped[bytes.size() - 20] ^= 0x10;
    ebnn::write_file_atomically(dir / "flipped.ebnn", flipped);
    CHECK_THROWS_AS(ebnn::load_model_file(dir / "flipped.ebnn", registry()), ebnn::ModelFileError);
    ebnn::write_file_atomically(dir / "cut.ebnn", bytes.substr(0, bytes.size() - 30));
    CHECK_THROWS_AS(ebnn::load_model_file(dir / "cut.ebnn", registry()), ebnn::ModelFileError);
}

TEST_CASE("mlp: a loaded model refits exactly like the original") {
    // The payload carries the random streams of later fits (split, shuffles),
    // so fitting the loaded model continues where the original would.
    const auto spec = mlp_test::spec(3, 2, kParams, 1);
    auto a = registry().create_approximator("mlp", spec);
    a->fit(data_with_slopes());
    std::stringstream bytes;
    a->save(bytes);
    auto b = registry().create_approximator("mlp", spec);
    b->load(bytes);
    const Matrix X = probe_inputs();
    for (std::uint64_t round = 0; round < 2; ++round) {
        const auto more = offset_data(3, 2, 30, 40 + round);
        a->fit(more);
        b->fit(more);
        CHECK(same(a->predict_many(X), b->predict_many(X)));
    }
}

TEST_CASE("mlp: version-2 payloads (no streams) still load, and refit differently (why version 3 saves them)") {
    auto a = make(3, 2, kParams, 1);
    a->fit(data_with_slopes());
    std::stringstream out;
    a->save(out);
    std::string v2 = out.str().substr(0, out.str().size() - 64);
    const std::uint32_t version = 2;
    std::memcpy(v2.data() + 8, &version, 4);
    auto b = make(3, 2, kParams, 1);  // the same seed: only the streams' positions differ
    std::istringstream in(v2);
    b->load(in);
    const Matrix X = probe_inputs();
    CHECK(same(a->predict_many(X), b->predict_many(X)));
    const auto more = offset_data(3, 2, 30, 40);
    a->fit(more);
    b->fit(more);
    CHECK_FALSE(same(a->predict_many(X), b->predict_many(X)));
}
