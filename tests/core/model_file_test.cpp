#include <catch2/catch.hpp>

#include <filesystem>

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
