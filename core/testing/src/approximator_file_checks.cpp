// The approximator checks of model files and of the plugin's own save/load.
#include "approximator_checks.hpp"

#include <sstream>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/files.hpp"
#include "ebnn/model_file.hpp"

namespace ebnn::conformance {

namespace fs = std::filesystem;

namespace {

std::string payload_of(const Approximator& model) {
    std::ostringstream out;
    model.save(out);
    return std::move(out).str();
}

ApproximatorSpec spec_with_seed(ApproximatorSpec spec, std::uint64_t seed) {
    spec.seed = seed;
    return spec;
}

/// A second fitted model, unlike the reference, for the plugin's own load()
/// to be tried on.
std::shared_ptr<Approximator> other_model(const ModelFactory& factory, const Problem& problem) {
    const std::uint64_t seed = factory.spec().seed;
    Rng rng(derive_seed(seed, "conformance/other"));
    auto other = factory.make(seed + 2);
    other->fit(problem.target.sample(rng, 25, false));
    return other;
}

/// The plugin's own load(): every defect is a ModelFileError, and the
/// object it was called on is left exactly as it was (strong guarantee).
void require_refused(Approximator& model, const Matrix& batch, const std::string& bytes, const std::string& what) {
    const Matrix before = predictions(model, batch);
    std::istringstream in(bytes);
    expect_throw<ModelFileError>([&] { model.load(in); }, what, "ModelFileError");
    require(identical(before, predictions(model, batch)), what + ": refused, but the model was changed");
}

}  // namespace

std::string check_save_load_round_trip(const Approximator& reference, const ModelFactory& factory,
                                       const ModelFiles& files, const Problem& problem) {
    const fs::path path = files.dir / "model.ebnn";
    save_model_file(path, files.plugin_name, factory.spec(), reference);
    const LoadedModel loaded = load_model_file(path, files.registry, files.expectation);
    require(loaded.model->input_dim() == problem.in && loaded.model->output_dim() == problem.out,
            "dimensions changed");
    require(identical(predictions(reference, problem.batch), predictions(*loaded.model, problem.batch)),
            "loaded model predicts differently");
    Vector g(problem.in), g1(problem.in);
    for (Index p = 0; p < problem.probes.cols(); ++p) {
        reference.vjp(problem.probes.col(p), problem.cotangents.col(p), g);
        loaded.model->vjp(problem.probes.col(p), problem.cotangents.col(p), g1);
        require(identical(g, g1), "loaded model has a different vjp");
    }
    require(payload_of(*loaded.model) == payload_of(reference), "saving the loaded model gives different bytes");
    return fmt::format("{} payload bytes; predictions, vjp and re-saved bytes identical", payload_of(reference).size());
}

std::string check_refit_after_load(const ModelFactory& factory, const ModelFiles& files, const Problem& problem) {
    // A loaded model must carry everything a later fit uses (learned
    // weights, scaling, random streams, ...): fitted once, saved, loaded,
    // then both fitted again on the same data, it and the original must
    // stay indistinguishable.
    const std::uint64_t seed = factory.spec().seed;
    Rng rng(derive_seed(seed, "conformance/refit"));
    auto original = factory.make(seed + 3);
    original->fit(problem.train);
    const fs::path path = files.dir / "refit.ebnn";
    save_model_file(path, files.plugin_name, spec_with_seed(factory.spec(), seed + 3), *original);
    const LoadedModel loaded = load_model_file(path, files.registry, files.expectation);
    for (int round = 1; round <= 2; ++round) {
        const TrainingSet more = problem.target.sample(rng, 30, false);
        original->fit(more);
        loaded.model->fit(more);
        require(identical(predictions(*original, problem.batch), predictions(*loaded.model, problem.batch)),
                fmt::format("after fit {} on new data the loaded model predicts differently from the "
                            "original: its saved state misses something fit() uses",
                            round));
    }
    return "fitted, saved, loaded, then fitted twice more: predictions identical";
}

std::string check_corrupt_file_refused(const Approximator& reference, const ModelFactory& factory,
                                       const ModelFiles& files) {
    const fs::path good = files.dir / "intact.ebnn", bad = files.dir / "bad.ebnn";
    save_model_file(good, files.plugin_name, factory.spec(), reference);
    const std::string bytes = read_file(good);
    for (const std::size_t cut : {bytes.size() / 2, bytes.size() - 1}) {
        write_file_atomically(bad, std::string_view(bytes).substr(0, cut));
        expect_throw<ModelFileError>([&] { load_model_file(bad, files.registry, files.expectation); },
                                     fmt::format("file cut to {} of {} bytes", cut, bytes.size()), "ModelFileError");
    }
    std::string flipped = bytes;
    flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x5a);
    write_file_atomically(bad, flipped);
    expect_throw<ModelFileError>([&] { load_model_file(bad, files.registry, files.expectation); },
                                 "file with a flipped byte", "ModelFileError");
    return "truncated and corrupted files -> ModelFileError";
}

std::string check_truncated_payload_refused(const Approximator& reference, const ModelFactory& factory,
                                            const Problem& problem) {
    auto other = other_model(factory, problem);
    const std::string payload = payload_of(reference);
    require(!payload.empty(), "save() wrote nothing");
    const std::vector<std::size_t> cuts = {0, 1, payload.size() / 4, payload.size() / 2, 3 * payload.size() / 4,
                                           payload.size() - 1};
    int tried = 0;
    for (const std::size_t cut : cuts) {
        if (cut >= payload.size()) continue;
        require_refused(*other, problem.batch, payload.substr(0, cut),
                        fmt::format("payload cut to {} of {} bytes", cut, payload.size()));
        ++tried;
    }
    return fmt::format("{} cuts -> ModelFileError, model unchanged", tried);
}

std::string check_trailing_bytes_refused(const Approximator& reference, const ModelFactory& factory,
                                         const Problem& problem) {
    auto other = other_model(factory, problem);
    require_refused(*other, problem.batch, payload_of(reference) + std::string("\x01trailing", 9),
                    "payload with 9 extra bytes");
    return "extra bytes -> ModelFileError, model unchanged";
}

}  // namespace ebnn::conformance
