#include <catch2/catch.hpp>

#include <filesystem>
#include <functional>
#include <utility>
#include <vector>

#include "ebnn/error.hpp"
#include "ebnn/files.hpp"
#include "ebnn/model_file.hpp"
#include "ebnn/registry.hpp"

using Catch::Matchers::Contains;

namespace {

struct Fixture {
    ebnn::PluginRegistry registry{{EBNN_TEST_PLUGIN_DIR}};
    std::filesystem::path dir = std::filesystem::path(EBNN_BINARY_DIR) / "test-model-files";
    ebnn::ApproximatorSpec spec;
    std::shared_ptr<ebnn::Approximator> model;

    Fixture() {
        std::filesystem::create_directories(dir);
        spec.input_dim = 2;
        spec.output_dim = 1;
        spec.seed = 17;
        model = registry.create_approximator("toy-linear", spec);
        ebnn::TrainingSet data;
        data.inputs.resize(2, 8);
        for (ebnn::Index j = 0; j < 8; ++j) data.inputs.col(j) << 0.1 * j, 1.0 - 0.05 * j * j;
        data.targets = (ebnn::Matrix(1, 2) << 3.0, -1.0).finished() * data.inputs;
        data.targets.array() += 0.5;
        model->fit(data);
    }
};

}  // namespace

TEST_CASE("model files round-trip exactly") {
    Fixture f;
    const auto path = f.dir / "linear.ebnn";
    ebnn::save_model_file(path, "toy-linear", f.spec, *f.model);
    const auto loaded = ebnn::load_model_file(path, f.registry);
    CHECK(loaded.plugin_name == "toy-linear");
    CHECK(loaded.spec.input_dim == 2);
    CHECK(loaded.spec.seed == 17);
    const ebnn::Vector x = (ebnn::Vector(2) << 0.3, -0.7).finished();
    CHECK(loaded.model->predict(x)[0] == f.model->predict(x)[0]);  // bitwise
}

TEST_CASE("truncated, corrupted and foreign files are refused") {
    Fixture f;
    const auto path = f.dir / "good.ebnn";
    ebnn::save_model_file(path, "toy-linear", f.spec, *f.model);
    const std::string bytes = ebnn::read_file(path);

    for (std::size_t cut : {std::size_t{0}, std::size_t{5}, std::size_t{20}, bytes.size() / 2, bytes.size() - 1}) {
        ebnn::write_file_atomically(f.dir / "cut.ebnn", bytes.substr(0, cut));
        CHECK_THROWS_AS(ebnn::load_model_file(f.dir / "cut.ebnn", f.registry), ebnn::ModelFileError);
    }
    for (std::size_t at : {std::size_t{9}, bytes.size() / 2, bytes.size() - 12}) {
        std::string flipped = bytes;
        flipped[at] = static_cast<char>(flipped[at] ^ 0x40);
        ebnn::write_file_atomically(f.dir / "flipped.ebnn", flipped);
        CHECK_THROWS_AS(ebnn::load_model_file(f.dir / "flipped.ebnn", f.registry), ebnn::ModelFileError);
    }
    ebnn::write_file_atomically(f.dir / "padded.ebnn", bytes + "x");
    CHECK_THROWS_WITH(ebnn::load_model_file(f.dir / "padded.ebnn", f.registry), Contains("padded.ebnn"));
    ebnn::write_file_atomically(f.dir / "foreign.ebnn", "PK\x03\x04 a zip file");
    CHECK_THROWS_WITH(ebnn::load_model_file(f.dir / "foreign.ebnn", f.registry), Contains("bad magic"));
}

namespace {

/// `good` with its header changed by `edit` and a valid checksum again: a
/// file that only the header checks can refuse.
std::filesystem::path with_header(const std::filesystem::path& good, const std::filesystem::path& out,
                                  const std::function<void(nlohmann::json&)>& edit) {
    auto contents = ebnn::read_model_file_contents(good);
    edit(contents.header);
    ebnn::write_file_atomically(out, ebnn::model_file_bytes(contents.header, contents.payload));
    return out;
}

}  // namespace

TEST_CASE("model_file_bytes and read_model_file_contents are the container save_model_file writes") {
    Fixture f;
    const auto path = f.dir / "container.ebnn";
    ebnn::save_model_file(path, "toy-linear", f.spec, *f.model);
    const auto contents = ebnn::read_model_file_contents(path);
    CHECK(contents.header["plugin"] == "toy-linear");
    CHECK(ebnn::model_file_bytes(contents.header, contents.payload) == ebnn::read_file(path));
}

TEST_CASE("a header's dimensions are checked against the limit and the caller's expectation before the model "
          "is built") {
    Fixture f;
    const auto good = f.dir / "dims.ebnn";
    ebnn::save_model_file(good, "toy-linear", f.spec, *f.model);
    for (const long long dim : {1000000000000LL, static_cast<long long>(ebnn::kMaxModelDim) + 1, 0LL, -3LL}) {
        INFO(dim);
        const auto bad = with_header(good, f.dir / "huge.ebnn", [&](auto& h) { h["input_dim"] = dim; });
        CHECK_THROWS_AS(ebnn::load_model_file(bad, f.registry), ebnn::ModelFileError);
        CHECK_THROWS_WITH(ebnn::load_model_file(bad, f.registry),
                          Contains("huge.ebnn") && Contains("\"input_dim\"") && Contains("1 to 1048576"));
    }
    const auto bad = with_header(good, f.dir / "wide.ebnn", [](auto& h) { h["output_dim"] = 1000000000000LL; });
    CHECK_THROWS_WITH(ebnn::load_model_file(bad, f.registry), Contains("wide.ebnn") && Contains("\"output_dim\""));

    CHECK_THROWS_WITH(ebnn::load_model_file(good, f.registry, {3, 1, ""}),
                      Contains("dims.ebnn") && Contains("\"input_dim\" is 2, expected 3"));
    CHECK_THROWS_WITH(ebnn::load_model_file(good, f.registry, {2, 4, ""}),
                      Contains("\"output_dim\" is 1, expected 4"));
    CHECK(ebnn::load_model_file(good, f.registry, {2, 1, ""}).model->input_dim() == 2);
}

TEST_CASE("a model file names its plugin by a bare name: a path is never loaded") {
    Fixture f;
    const auto good = f.dir / "named.ebnn";
    ebnn::save_model_file(good, "toy-linear", f.spec, *f.model);
    const std::string library = (std::filesystem::path(EBNN_TEST_PLUGIN_DIR) / "ebnn-toy-linear.so").string();
    for (const std::string& name : {library, std::string("./ebnn-toy-linear.so"), std::string("toy-linear.so"),
                                   std::string("../toy-linear"), std::string("Toy-Linear"), std::string(""),
                                   std::string("-toy")}) {
        INFO(name);
        const auto bad = with_header(good, f.dir / "pathy.ebnn", [&](auto& h) { h["plugin"] = name; });
        CHECK_THROWS_AS(ebnn::load_model_file(bad, f.registry), ebnn::ModelFileError);
        CHECK_THROWS_WITH(ebnn::load_model_file(bad, f.registry), Contains("pathy.ebnn") && Contains("\"plugin\""));
    }
    CHECK(ebnn::is_bare_plugin_name("toy-linear"));
    CHECK(ebnn::is_bare_plugin_name("mlp2_b"));
    CHECK_FALSE(ebnn::is_bare_plugin_name("ebnn-mlp.so"));
    // Saving a path would write a file nobody may load.
    CHECK_THROWS_AS(ebnn::save_model_file(f.dir / "x.ebnn", library, f.spec, *f.model), ebnn::ModelFileError);

    // A caller that holds the plugin under a path (check-plugin PATH) says so;
    // the header must still name that plugin.
    const auto loaded = ebnn::load_model_file(good, f.registry, {0, 0, library});
    CHECK(loaded.model->input_dim() == 2);
    const auto other = with_header(good, f.dir / "other.ebnn", [](auto& h) { h["plugin"] = "toy-env"; });
    CHECK_THROWS_WITH(ebnn::load_model_file(other, f.registry, {0, 0, library}),
                      Contains("other.ebnn") && Contains("\"plugin\" is 'toy-env'"));
}

TEST_CASE("header fields of the wrong type are ModelFileErrors naming the file and the key") {
    Fixture f;
    const auto good = f.dir / "typed.ebnn";
    ebnn::save_model_file(good, "toy-linear", f.spec, *f.model);
    const std::vector<std::pair<std::string, nlohmann::json>> cases = {
        {"plugin", 7}, {"input_dim", "2"}, {"input_dim", 2.5}, {"output_dim", nullptr},
        {"params", nlohmann::json::array()}, {"seed", -1}, {"seed", "17"}};
    for (const auto& entry : cases) {
        // Named copies: clang 14 cannot capture structured bindings in lambdas.
        const std::string& key = entry.first;
        const nlohmann::json& value = entry.second;
        INFO(key << " = " << value.dump());
        const auto bad = with_header(good, f.dir / "mistyped.ebnn", [&](auto& h) { h[key] = value; });
        CHECK_THROWS_AS(ebnn::load_model_file(bad, f.registry), ebnn::ModelFileError);
        CHECK_THROWS_WITH(ebnn::load_model_file(bad, f.registry),
                          Contains("mistyped.ebnn") && Contains("\"" + key + "\"") && !Contains("json.exception"));
        const auto missing = with_header(good, f.dir / "missing.ebnn", [&](auto& h) { h.erase(key); });
        CHECK_THROWS_WITH(ebnn::load_model_file(missing, f.registry),
                          Contains("missing.ebnn") && Contains("\"" + key + "\" is missing"));
    }
    const auto array = with_header(good, f.dir / "array.ebnn", [](auto& h) { h = nlohmann::json::array(); });
    CHECK_THROWS_WITH(ebnn::load_model_file(array, f.registry), Contains("array.ebnn") && Contains("not a JSON object"));
}
