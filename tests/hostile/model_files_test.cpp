// Saved domain theories and model files are input like any other: a folder
// someone hands over must not make `ebnn run` allocate terabytes, load a
// library it names, read files outside the folder, or fail with a json
// exception; and a cache folder a killed run left behind must heal.
#include <catch2/catch.hpp>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/model_file.hpp"
#include "hostile.hpp"

using namespace ebnn::hostile;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

/// One EBNN variant of the harness's small experiment.
json small_train_config() {
    auto config = small_experiment();
    config["variants"] = {{{"name", "EBNN"}}};
    return config;
}

/// A scratch folder holding a domain theory trained by the program under
/// test (dt/) and a config that uses it (exp.json).
struct SavedTheory {
    ScratchDir dir;
    explicit SavedTheory(const std::string& name) : dir(name) {
        write_file(dir / "train.json", small_train_config().dump(2));
        const auto trained = run(ebnn_program(), {"train-domain-theory", "train.json", "--out", "dt"}, dir.path);
        INFO(trained.err);
        REQUIRE(trained.exit_code == 0);
        auto config = small_train_config();
        config["domain_theory"] = {{"path", "dt"}};
        write_file(dir / "exp.json", config.dump(2));
    }
    fs::path theory() const { return dir / "dt"; }
    json manifest() const { return json::parse(read_file(dir / "dt/manifest.json")); }
    void set_manifest(const std::string& pointer, const json& value) const {
        auto m = manifest();
        m[json::json_pointer(pointer)] = value;
        write_file(dir / "dt/manifest.json", m.dump(2));
    }
    /// Rewrites a model file's header, with a valid checksum again.
    void edit_header(const std::string& model, const std::function<void(json&)>& edit) const {
        auto contents = ebnn::read_model_file_contents(theory() / model);
        edit(contents.header);
        write_file(theory() / model, ebnn::model_file_bytes(contents.header, contents.payload));
    }
    Outcome run_experiment(const std::string& mode = "") const {
        std::vector<std::string> args{"run", "exp.json", "--quiet", "--out", "out"};
        if (!mode.empty()) args.push_back(mode);
        return run(ebnn_program(), args, dir.path);
    }
};

/// The run is refused (exit 2, `ebnn: error:`, every one of `named`) and
/// has written or changed nothing.
void refused(const SavedTheory& t, const std::vector<std::string>& named) {
    const auto before = snapshot(t.dir.path);
    for (const std::string mode : {"--check", ""}) {
        const auto outcome = t.run_experiment(mode);
        INFO("ebnn run " << mode << ": " << outcome.err);
        CHECK(outcome.exit_code == 2);
        CHECK_THAT(outcome.err, StartsWith("ebnn: error: "));
        for (const auto& what : named) CHECK_THAT(outcome.err, Contains(what));
        CHECK_THAT(outcome.err, !Contains("json.exception"));
        CHECK(snapshot(t.dir.path) == before);
    }
}

}  // namespace

TEST_CASE("a model file declaring 10^12 inputs (valid checksum) is refused before anything is allocated",
          "[hostile][model-files]") {
    SavedTheory t("model-huge-dims");
    t.edit_header("action-0.ebnnmodel", [](json& h) { h["input_dim"] = 1000000000000LL; });
    refused(t, {"action-0.ebnnmodel", "\"input_dim\""});
    // Within the limit but not what the manifest says: refused the same way.
    t.edit_header("action-0.ebnnmodel", [](json& h) { h["input_dim"] = 40000; });
    refused(t, {"action-0.ebnnmodel", "\"input_dim\" is 40000, expected 4"});
}

TEST_CASE("a model file naming its plugin by a path is refused: no library it names is loaded",
          "[hostile][model-files]") {
    SavedTheory t("model-plugin-path");
    // A real plugin library: before the fix it was loaded and the run succeeded.
    const auto library = ebnn_program().parent_path().parent_path() / "plugins" / "ebnn-mlp.so";
    REQUIRE(fs::exists(library));
    t.edit_header("action-1.ebnnmodel", [&](json& h) { h["plugin"] = library.string(); });
    refused(t, {"action-1.ebnnmodel", "\"plugin\""});
    // The manifest's plugin field is held to the same rule.
    SavedTheory u("manifest-plugin-path");
    u.set_manifest("/approximator/plugin", library.string());
    refused(u, {"manifest.json", "/approximator/plugin"});
}

TEST_CASE("manifest model names that leave the folder are refused, the file outside is never used",
          "[hostile][model-files]") {
    SavedTheory t("manifest-outside");
    // A valid model file outside the folder, which an unchecked loader reads and uses.
    fs::copy_file(t.theory() / "action-0.ebnnmodel", t.dir / "outside.ebnnmodel");
    for (const std::string& name : {std::string("../outside.ebnnmodel"), (t.dir / "outside.ebnnmodel").string()}) {
        INFO(name);
        t.set_manifest("/models/0", name);
        refused(t, {"manifest.json", "/models/0"});
    }
    t.set_manifest("/models/0", "action-0.ebnnmodel");
    fs::create_symlink(t.dir / "outside.ebnnmodel", t.theory() / "link.ebnnmodel");
    t.set_manifest("/models/2", "link.ebnnmodel");
    refused(t, {"link.ebnnmodel", "outside the domain theory's folder"});
}

TEST_CASE("manifest fields of the wrong type are errors naming the manifest and the key, not json exceptions",
          "[hostile][model-files]") {
    SavedTheory t("manifest-types");
    const std::string good = read_file(t.dir / "dt/manifest.json");
    const std::vector<std::pair<std::string, json>> cases = {{"/observation_dim", "4"},
                                                              {"/action_count", "5"},
                                                              {"/payoff_scale", "100"},
                                                              {"/test_rms", "small"},
                                                              {"/models", {0, 1, 2, 3, 4}},
                                                              {"/environment", "simworld"},
                                                              {"/approximator/plugin", 5}};
    for (const auto& [pointer, value] : cases) {
        INFO(pointer << " = " << value.dump());
        write_file(t.dir / "dt/manifest.json", good);
        t.set_manifest(pointer, value);
        refused(t, {"manifest.json", pointer});
    }
}

TEST_CASE("temporary files a killed cache write left are deleted by the next run, the cache records versions",
          "[hostile][model-files]") {
    ScratchDir dir("cache-leftovers");
    auto config = small_train_config();
    config["domain_theory"]["cache_dir"] = "cache";
    write_file(dir / "exp.json", config.dump(2));
    const std::vector<std::string> args{"run", "exp.json", "--quiet", "--out", "out"};
    auto outcome = run(ebnn_program(), args, dir.path);
    INFO(outcome.err);
    REQUIRE(outcome.exit_code == 0);
    std::vector<fs::path> entries;
    for (const auto& e : fs::directory_iterator(dir / "cache")) entries.push_back(e.path());
    REQUIRE(entries.size() == 1);
    const fs::path folder = entries.front();

    // The cache key and the record name the code that trained the models.
    const auto manifest = json::parse(read_file(folder / "manifest.json"));
    const auto version = run(ebnn_program(), {"--version"}, dir.path);
    REQUIRE(manifest.contains("versions"));
    CHECK_THAT(version.out, Contains(manifest["versions"]["ebnn"].get<std::string>()));
    CHECK(manifest["versions"]["plugins"].contains("mlp"));
    CHECK(manifest["versions"]["plugins"].contains("simworld"));

    // A writer killed after one model file: temporaries, no manifest.
    fs::remove(folder / "manifest.json");
    const std::vector<std::string> leftovers{".action-1.ebnnmodel.tmp8812345", ".manifest.json.tmp77"};
    for (const auto& name : leftovers) write_file(folder / name, "half written");
    fs::remove_all(dir / "out");
    outcome = run(ebnn_program(), args, dir.path);
    INFO(outcome.err);
    CHECK(outcome.exit_code == 0);
    CHECK(fs::exists(folder / "manifest.json"));
    for (const auto& name : leftovers) CHECK_FALSE(fs::exists(folder / name));
}
