// Domain-theory folders (core/experiment/include/ebnn/experiment/domain_theory_store.hpp):
// the fuzzed input is the folder's manifest.json, next to real model files
// of a tiny domain theory that the target trains once at start-up (simworld,
// nearest-neighbour action models). Each input is loaded as a config's
// "domain_theory": {"path": ...} loads it (expected environment and
// dimensions) and as the train-once cache does (environment only).
// Seeds: the manifest `ebnn train-domain-theory` writes (make_seeds.sh).
#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/registry.hpp"
#include "fuzz_support.hpp"

namespace {

namespace ex = ebnn::experiment;

struct Trained {
    std::filesystem::path dir;
    ex::DomainTheoryExpectation expected;
};

/// The same settings as tests/fuzz/seed-domain-theory.json, so that the
/// seed manifest matches the model files trained here.
const Trained& trained() {
    static const Trained t = [] {
        auto& registry = ebnn::fuzz::registry();
        ex::DomainTheorySettings s;
        s.env_plugin = "simworld";
        s.env_params = registry.resolve_params("simworld", nlohmann::json::object());
        s.plugin = "nearest";
        s.params = registry.resolve_params("nearest", nlohmann::json::object());
        s.examples_per_action = 8;
        s.test_examples_per_action = 8;
        s.walk_length = 5;
        s.seed = 1;
        Trained result;
        result.dir = ebnn::fuzz::scratch_dir() / "domain-theory";
        std::filesystem::create_directories(result.dir);
        const auto dt = ex::train_domain_theory(s, registry, result.dir);
        result.expected = {s.env_plugin, s.env_params, dt.models->observation_dim(), dt.models->action_count()};
        return result;
    }();
    return t;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    (void)trained();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const Trained& t = trained();
    ebnn::fuzz::write_scratch("domain-theory/manifest.json", ebnn::fuzz::as_text(data, size));
    ebnn::fuzz::expect_only_ebnn_errors(
        [&] { (void)ex::load_domain_theory(t.dir, ebnn::fuzz::registry(), t.expected, "fuzz"); });
    const ex::DomainTheoryExpectation cache_style{t.expected.env_plugin, t.expected.env_params, 0, 0};
    ebnn::fuzz::expect_only_ebnn_errors(
        [&] { (void)ex::load_domain_theory(t.dir, ebnn::fuzz::registry(), cache_style, "fuzz"); });
    return 0;
}
