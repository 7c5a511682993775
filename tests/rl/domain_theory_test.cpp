// Domain theories: sampled transitions, training, saving, loading, caching.
#include <catch2/catch.hpp>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "ebnn/error.hpp"
#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/files.hpp"
#include "ebnn/model_file.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/rl/domain_theory_training.hpp"
#include "ebnn/version.hpp"
#include "rl_test_support.hpp"

using namespace ebnn;

namespace {

experiment::DomainTheorySettings toy_settings() {
    experiment::DomainTheorySettings s;
    s.env_plugin = "toy-env";
    s.env_params = nlohmann::json::object();
    s.plugin = "toy-linear";
    s.params = {{"bias", 0.0}};
    s.examples_per_action = 30;
    s.test_examples_per_action = 50;
    s.walk_length = 5;
    s.payoff_scale = 100.0;
    s.seed = 7;
    return s;
}

const experiment::DomainTheoryExpectation toy_fits{"toy-env", nlohmann::json::object(), 1, 2};

/// The manifest of `dir` edited by `edit`.
void edit_manifest(const std::filesystem::path& dir, const std::function<void(nlohmann::json&)>& edit) {
    auto manifest = nlohmann::json::parse(read_file(dir / "manifest.json"));
    edit(manifest);
    test::write_json(dir / "manifest.json", manifest);
}

/// A toy domain theory saved in good/, with its manifest's text, to edit
/// and restore.
struct SavedToy {
    test::TempDir dir;
    PluginRegistry registry{{EBNN_TEST_PLUGIN_DIR}};
    std::filesystem::path good = dir / "good";
    std::string saved;
    SavedToy() {
        experiment::train_domain_theory(toy_settings(), registry, good);
        saved = read_file(good / "manifest.json");
    }
    /// The saved manifest with `pointer` set to `value`.
    void manifest_with(const std::string& pointer, const nlohmann::json& value) const {
        write_file_atomically(good / "manifest.json", saved);
        edit_manifest(good, [&](auto& m) { m[nlohmann::json::json_pointer(pointer)] = value; });
    }
};

}  // namespace

TEST_CASE("random transitions fill every action's quota with consistent targets") {
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    const auto env = registry.create_environment("toy-env", nlohmann::json::object());
    const auto data = rl::sample_transitions(*env, 25, 4, 100.0, 3);
    REQUIRE(data.inputs.size() == 2);
    for (int a = 0; a < 2; ++a) {
        const auto& X = data.inputs[static_cast<std::size_t>(a)];
        const auto& Y = data.targets[static_cast<std::size_t>(a)];
        REQUIRE(X.cols() == 25);
        REQUIRE(Y.rows() == 2);
        // The corridor moves by exactly +-1, and pays 100 (scaled: 1) at x >= 3.
        for (Index i = 0; i < 25; ++i) {
            CHECK(Y(0, i) == X(0, i) + (a == 1 ? 1.0 : -1.0));
            CHECK(Y(1, i) == (Y(0, i) >= 3.0 ? 1.0 : 0.0));
        }
    }
    // Same seed, same data.
    const auto again = rl::sample_transitions(*env, 25, 4, 100.0, 3);
    CHECK(again.inputs[0] == data.inputs[0]);
    CHECK(again.targets[1] == data.targets[1]);
}

TEST_CASE("a trained domain theory is saved, reloads to the same predictions, and is cached by its settings") {
    test::TempDir dir;
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    const auto s = toy_settings();
    const auto trained = experiment::train_domain_theory(s, registry, dir / "dt");
    CHECK(trained.trained_now);
    CHECK(trained.test_rms >= 0.0);
    CHECK(trained.manifest["observation_dim"] == 1);
    CHECK(trained.manifest["examples_per_action"] == 30);
    const auto versions = s.code_versions(registry);
    CHECK(trained.manifest["key"] == s.key(versions));
    CHECK(trained.manifest["versions"] == versions);

    const experiment::DomainTheoryExpectation fits{"toy-env", nlohmann::json::object(), 1, 2};
    const auto loaded = experiment::load_domain_theory(dir / "dt", registry, fits, "test");
    const Vector x = Vector::Constant(1, 1.5);
    for (int a = 0; a < 2; ++a) CHECK(loaded.models->model(a).predict(x) == trained.models->model(a).predict(x));
    CHECK(loaded.test_rms == trained.test_rms);

    const experiment::DomainTheoryExpectation other{"toy-env", nlohmann::json::object(), 3, 2};
    CHECK_THROWS_AS(experiment::load_domain_theory(dir / "dt", registry, other, "test"), DimensionError);

    experiment::DomainTheoryCache cache(dir / "cache", registry);
    const auto first = cache.get(s);
    CHECK(first.trained_now);
    CHECK_FALSE(cache.get(s).trained_now);  // in memory
    experiment::DomainTheoryCache fresh(dir / "cache", registry);
    const auto from_disk = fresh.get(s);
    CHECK_FALSE(from_disk.trained_now);  // from the folder the first cache wrote
    CHECK(from_disk.models->model(1).predict(x) == first.models->model(1).predict(x));
    auto other_seed = s;
    other_seed.seed = 8;
    CHECK(other_seed.key(versions) != s.key(versions));
    CHECK(fresh.get(other_seed).trained_now);
}

TEST_CASE("the cache key and the manifest carry the versions of ebnn and of the plugins") {
    test::TempDir dir;
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    const auto s = toy_settings();
    const auto versions = s.code_versions(registry);
    CHECK(versions["ebnn"] == kVersion);
    CHECK(versions["plugin_api"] == kPluginApiVersion);
    CHECK(versions["plugins"]["toy-env"] == registry.info("toy-env").version);
    CHECK(versions["plugins"]["toy-linear"] == registry.info("toy-linear").version);
    // Any other build of ebnn or of a plugin trains its own domain theory.
    for (const char* pointer : {"/ebnn", "/plugins/toy-linear", "/plugins/toy-env"}) {
        auto changed = versions;
        changed[nlohmann::json::json_pointer(pointer)] = "0.0.0-other";
        CHECK(s.key(changed) != s.key(versions));
    }
    experiment::DomainTheoryCache cache(dir / "cache", registry);
    const auto dt = cache.get(s);
    CHECK(dt.dir.filename() == s.key(versions));
    CHECK(dt.manifest["versions"] == versions);
}

TEST_CASE("temporary files of a killed cache write are deleted by the next writer, never read") {
    test::TempDir dir;
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    const auto s = toy_settings();
    const auto folder = dir / "cache" / s.key(s.code_versions(registry));
    // What a writer killed half-way leaves: one model file, temporaries, no manifest.
    std::filesystem::create_directories(folder);
    write_file_atomically(folder / "action-0.ebnnmodel", "stale, never read");
    const std::vector<std::string> leftovers{".action-1.ebnnmodel.tmp123456789", ".manifest.json.tmp42"};
    for (const auto& name : leftovers) write_file_atomically(folder / name, "half written");
    write_file_atomically(folder / ".notes.tmpx", "not ours: kept");

    experiment::DomainTheoryCache cache(dir / "cache", registry);
    const auto dt = cache.get(s);
    CHECK(dt.trained_now);
    for (const auto& name : leftovers) CHECK_FALSE(std::filesystem::exists(folder / name));
    CHECK(std::filesystem::exists(folder / ".notes.tmpx"));
    CHECK(std::filesystem::exists(folder / "manifest.json"));
    CHECK(std::filesystem::exists(folder / ".ebnn-write.lock"));
    CHECK(load_model_file(folder / "action-0.ebnnmodel", registry).model->input_dim() == 1);

    // The same for a folder written by train_domain_theory (train-domain-theory --out).
    write_file_atomically(dir / "out" / ".action-0.ebnnmodel.tmp7", "half written");
    experiment::train_domain_theory(s, registry, dir / "out");
    CHECK_FALSE(std::filesystem::exists(dir / "out" / ".action-0.ebnnmodel.tmp7"));
}

TEST_CASE("a manifest field of the wrong type is a ModelFileError naming the manifest and the key") {
    SavedToy t;
    const std::vector<std::pair<std::string, nlohmann::json>> cases = {
        {"/observation_dim", "1"},        {"/observation_dim", 1000000000000LL},
        {"/action_count", 2.5},           {"/action_count", "2"},
        {"/payoff_scale", "100"},         {"/payoff_scale", -1},
        {"/test_rms", "low"},             {"/key", 5},
        {"/versions", "1.0"},             {"/environment", "toy-env"},
        {"/environment/plugin", 3},       {"/approximator", nullptr},
        {"/approximator/plugin", 1},      {"/approximator/params", "none"},
        {"/models", "action-0.ebnnmodel"}, {"/models/1", 2},
        {"/models", {"action-0.ebnnmodel"}}};
    for (const auto& [pointer, value] : cases) {
        INFO(pointer << " = " << value.dump());
        t.manifest_with(pointer, value);
        const auto load = [&] { experiment::load_domain_theory(t.good, t.registry, toy_fits, "exp.json: /dt/path"); };
        CHECK_THROWS_AS(load(), ModelFileError);
        CHECK_THROWS_WITH(load(), Catch::Contains("exp.json: /dt/path") && Catch::Contains("manifest.json") &&
                                      Catch::Contains(pointer.substr(0, pointer.find('/', 1))) &&
                                      !Catch::Contains("json.exception"));
    }
    write_file_atomically(t.good / "manifest.json", t.saved);
    edit_manifest(t.good, [](auto& m) { m.erase("payoff_scale"); });
    CHECK_THROWS_WITH(experiment::load_domain_theory(t.good, t.registry, toy_fits, "t"),
                      Catch::Contains("/payoff_scale: missing"));
    t.manifest_with("/format", "1");
    CHECK_THROWS_AS(experiment::load_domain_theory(t.good, t.registry, toy_fits, "t"), ModelFileError);
}

TEST_CASE("a manifest names plugins by bare names and model files inside its folder only") {
    SavedToy t;
    // A valid model file outside the folder: it must not be used.
    std::filesystem::copy_file(t.good / "action-0.ebnnmodel", t.dir / "outside.ebnnmodel");
    const std::string library = (std::filesystem::path(EBNN_TEST_PLUGIN_DIR) / "ebnn-toy-linear.so").string();
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"/models/0", "../outside.ebnnmodel"},
        {"/models/0", (t.dir / "outside.ebnnmodel").string()},
        {"/models/0", "sub/action-0.ebnnmodel"},
        {"/models/0", ".."},
        {"/models/0", ""},
        {"/approximator/plugin", library},
        {"/approximator/plugin", "ebnn-toy-linear.so"}};
    for (const auto& [pointer, value] : cases) {
        INFO(pointer << " = " << value);
        t.manifest_with(pointer, value);
        const auto read = [&] { experiment::read_domain_theory_manifest(t.good, toy_fits, "exp.json: /dt/path"); };
        CHECK_THROWS_AS(read(), ModelFileError);
        CHECK_THROWS_WITH(read(), Catch::Contains("manifest.json: " + pointer));
    }
    // A plain name that is a symbolic link out of the folder.
    std::filesystem::create_symlink(t.dir / "outside.ebnnmodel", t.good / "link.ebnnmodel");
    t.manifest_with("/models/0", "link.ebnnmodel");
    CHECK_THROWS_WITH(experiment::load_domain_theory(t.good, t.registry, toy_fits, "t"),
                      Catch::Contains("link.ebnnmodel") && Catch::Contains("outside the domain theory's folder"));
}

TEST_CASE("model files are checked against the manifest's dimensions before they are built") {
    SavedToy t;
    const auto& good = t.good;
    auto& registry = t.registry;
    auto contents = read_model_file_contents(good / "action-1.ebnnmodel");
    contents.header["input_dim"] = 1000000000000LL;
    write_file_atomically(good / "action-1.ebnnmodel", model_file_bytes(contents.header, contents.payload));
    CHECK_THROWS_AS(experiment::load_domain_theory(good, registry, toy_fits, "t"), ModelFileError);
    CHECK_THROWS_WITH(experiment::load_domain_theory(good, registry, toy_fits, "t"),
                      Catch::Contains("action-1.ebnnmodel") && Catch::Contains("\"input_dim\""));
    contents.header["input_dim"] = 3;
    write_file_atomically(good / "action-1.ebnnmodel", model_file_bytes(contents.header, contents.payload));
    CHECK_THROWS_WITH(experiment::load_domain_theory(good, registry, toy_fits, "t"),
                      Catch::Contains("action-1.ebnnmodel") && Catch::Contains("\"input_dim\" is 3, expected 1"));
}
