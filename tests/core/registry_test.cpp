#include <catch2/catch.hpp>

#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <typeinfo>

#include "ebnn/error.hpp"
#include "ebnn/registry.hpp"

using Catch::Matchers::Contains;

namespace {
ebnn::PluginRegistry test_registry() { return ebnn::PluginRegistry({EBNN_TEST_PLUGIN_DIR}); }
ebnn::ApproximatorSpec spec(ebnn::Index in, ebnn::Index out) {
    ebnn::ApproximatorSpec s;
    s.input_dim = in;
    s.output_dim = out;
    return s;
}
}  // namespace

TEST_CASE("plugins are found by name and report their metadata") {
    ebnn::PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    const auto& info = registry.info("toy-linear");
    CHECK(info.name == "toy-linear");
    CHECK(info.kind == ebnn::PluginKind::approximator);
    CHECK(info.api_version == ebnn::kPluginApiVersion);
    CHECK(info.file.filename() == "ebnn-toy-linear.so");
    CHECK(info.parameter_schema["properties"].contains("bias"));

    auto model = registry.create_approximator("toy-linear", spec(2, 1));
    CHECK(model->predict(ebnn::Vector::Ones(2))[0] == 0.0);
}

TEST_CASE("the search path starts with explicit folders, then the environment") {
    ::setenv("EBNN_PLUGIN_PATH", "/tmp/ebnn-a:/tmp/ebnn-b", 1);
    const auto path = ebnn::PluginRegistry::default_search_path({"/opt/first"});
    ::unsetenv("EBNN_PLUGIN_PATH");
    REQUIRE(path.size() >= 4);
    CHECK(path[0] == "/opt/first");
    CHECK(path[1] == "/tmp/ebnn-a");
    CHECK(path[2] == "/tmp/ebnn-b");
}

TEST_CASE("a missing plugin names every folder searched") {
    ebnn::PluginRegistry registry({EBNN_TEST_PLUGIN_DIR, "/nonexistent/plugins"});
    CHECK_THROWS_AS(registry.info("no-such-plugin"), ebnn::PluginError);
    CHECK_THROWS_WITH(registry.info("no-such-plugin"),
                      Contains("no-such-plugin") && Contains(EBNN_TEST_PLUGIN_DIR) &&
                          Contains("/nonexistent/plugins") && Contains("does not exist"));
}

TEST_CASE("a plugin of another API version is refused, naming both versions") {
    auto registry = test_registry();
    const auto theirs = std::to_string(ebnn::kPluginApiVersion + 1);
    const auto ours = std::to_string(ebnn::kPluginApiVersion);
    CHECK_THROWS_WITH(registry.info("future-api"),
                      Contains("version " + theirs) && Contains("version " + ours));
}

TEST_CASE("a library without the entry point, or a file that is no library, is refused") {
    auto registry = test_registry();
    CHECK_THROWS_WITH(registry.info("no-entry"), Contains("not an EBNN plugin"));
    const std::string bogus = std::string(EBNN_BINARY_DIR) + "/ebnn-bogus.so";
    { std::ofstream(bogus) << "not an ELF file"; }
    // The loader's own message (from dlerror) is part of the error.
    CHECK_THROWS_WITH(registry.info(bogus), Contains("cannot load plugin") && Contains("ebnn-bogus.so:"));
}

TEST_CASE("a plugin of the wrong kind is refused where the other kind is needed") {
    auto registry = test_registry();
    CHECK_THROWS_WITH(registry.create_approximator("toy-env", spec(1, 1), "exp.json: /q_function"),
                      Contains("exp.json: /q_function") && Contains("is an environment"));
    CHECK_THROWS_AS(registry.create_environment("toy-linear", {}), ebnn::PluginError);
}

TEST_CASE("parameters are validated against the plugin's schema, with defaults") {
    auto registry = test_registry();
    CHECK(registry.resolve_params("toy-linear", {}) == nlohmann::json{{"bias", 0.0}});
    CHECK_THROWS_WITH(registry.create_approximator("toy-linear", [] {
                          auto s = spec(1, 1);
                          s.params = {{"bias", "high"}};
                          return s;
                      }(), "exp.json: /q_function/params"),
                      Contains("exp.json: /q_function/params") && Contains("at /bias"));
    CHECK_THROWS_WITH(registry.resolve_params("toy-linear", {{"colour", 1}}), Contains("colour"));
}

TEST_CASE("created objects outlive the registry that loaded them") {
    std::shared_ptr<ebnn::Approximator> model;
    std::shared_ptr<ebnn::Environment> env;
    {
        auto registry = test_registry();
        auto s = spec(1, 1);
        s.params = {{"bias", 2.5}};
        model = registry.create_approximator("toy-linear", s);
        env = registry.create_environment("toy-env", {});
    }
    // The registry is gone: the libraries must still be mapped (they stay
    // loaded for the life of the process), so virtual calls and destruction
    // keep working.
    CHECK(model->predict(ebnn::Vector::Zero(1))[0] == 2.5);
    env->reset(2);
    CHECK(env->step(1).terminated);
    model.reset();
    env.reset();
}

TEST_CASE("discover lists valid plugins and reports broken ones") {
    auto registry = test_registry();
    std::vector<std::string> problems;
    const auto found = registry.discover(&problems);
    auto has = [&](const std::string& name) {
        return std::any_of(found.begin(), found.end(), [&](auto& p) { return p.name == name; });
    };
    CHECK(has("toy-linear"));
    CHECK(has("toy-env"));
    CHECK_FALSE(has("future-api"));
    CHECK(problems.size() >= 2);  // future-api and no-entry
}

TEST_CASE("an ebnn::Error from a plugin's factory keeps its class and gains the context") {
    auto registry = test_registry();
    auto s = spec(2, 1);
    s.params = {{"factory_throws", "config_error"}};
    CHECK_THROWS_AS(registry.create_approximator("throwing", s, "exp.json: /q_function/params"), ebnn::ConfigError);
    CHECK_THROWS_WITH(registry.create_approximator("throwing", s, "exp.json: /q_function/params"),
                      "exp.json: /q_function/params: plugin 'throwing': /size: must be at most 3, got 7");
}

TEST_CASE("a factory's std::runtime_error or int becomes a PluginError naming the plugin") {
    auto registry = test_registry();
    auto s = spec(2, 1);
    s.params = {{"factory_throws", "runtime_error"}};
    CHECK_THROWS_AS(registry.create_approximator("throwing", s, "exp.json: /q"), ebnn::PluginError);
    CHECK_THROWS_WITH(registry.create_approximator("throwing", s, "exp.json: /q"),
                      "exp.json: /q: plugin 'throwing': cannot open /dev/gpu0");
    s.params = {{"factory_throws", "int"}};  // aborted the host before (std::terminate)
    CHECK_THROWS_WITH(registry.create_approximator("throwing", s, "exp.json: /q"),
                      Contains("plugin 'throwing'") && Contains("not a std::exception"));
}

TEST_CASE("an exception a plugin object throws survives the registry and the object") {
    // The defect: ebnn::Error's vtable lived in the plugin (hidden, inline),
    // and the registry and the object, destroyed while the stack unwinds,
    // unloaded the library before the handler called what(): SIGSEGV.
    std::string message;
    bool core_type = false;
    try {
        auto registry = test_registry();
        auto s = spec(2, 1);
        s.params = {{"fit_throws", true}};
        auto model = registry.create_approximator("throwing", s);
        ebnn::TrainingSet data;
        model->fit(data);
    } catch (const ebnn::Error& e) {
        message = e.what();
        core_type = typeid(e) == typeid(ebnn::NumericalError);
    }
    CHECK(message == "throwing: loss became NaN in epoch 3");
    CHECK(core_type);
}

TEST_CASE("a plugin library stays loaded after its registry and objects are gone") {
    std::filesystem::path file;
    {
        auto registry = test_registry();
        file = registry.info("toy-linear").file;
        registry.create_approximator("toy-linear", spec(1, 1));
    }
    void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_NOLOAD);
    CHECK(handle != nullptr);
    if (handle) ::dlclose(handle);  // drops only the reference RTLD_NOLOAD added
}

TEST_CASE("a plugin built with another ABI is refused, naming what differs") {
    auto registry = test_registry();
    CHECK_THROWS_AS(registry.info("abi-mismatch"), ebnn::PluginError);
    CHECK_THROWS_WITH(registry.info("abi-mismatch"),
                      Contains("ebnn-abi-mismatch.so") && Contains("another ABI") &&
                          Contains("EIGEN_MAX_ALIGN_BYTES: plugin 64, host " +
                                   std::to_string(EIGEN_MAX_ALIGN_BYTES)));
}

TEST_CASE("an ABI fingerprint reports every field that differs") {
    const auto host = ebnn::abi_fingerprint();
    CHECK(ebnn::abi_differences(host, host).empty());
    auto other = host;
    other.eigen_version = 30309;
    other.cxx11_string_abi = 0;
    const auto text = ebnn::abi_differences(other, host);
    CHECK_THAT(text, Contains("Eigen version: plugin 3.3.9, host ") && Contains("_GLIBCXX_USE_CXX11_ABI: plugin 0, host 1"));
}

TEST_CASE("a plugin entry of an unknown kind is refused, naming the kind") {
    auto registry = test_registry();
    CHECK_THROWS_WITH(registry.info("bad-kind"), Contains("ebnn-bad-kind.so") && Contains("kind 7") &&
                                                     Contains("neither 1 (approximator) nor 2 (environment)"));
}

TEST_CASE("a FIFO or a folder on the search path is refused, not opened") {
    // dlopen of a FIFO blocked for ever: `ebnn plugins` hung.
    const auto dir = std::filesystem::temp_directory_path() / ("ebnn-registry-fifo-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir / "ebnn-folder.so");
    REQUIRE(::mkfifo((dir / "ebnn-fifo.so").c_str(), 0600) == 0);
    ebnn::PluginRegistry registry({dir});
    CHECK_THROWS_AS(registry.info("fifo"), ebnn::PluginError);
    CHECK_THROWS_WITH(registry.info("fifo"), Contains("ebnn-fifo.so") && Contains("not a regular file (a FIFO)"));
    CHECK_THROWS_WITH(registry.info("folder"), Contains("ebnn-folder.so") && Contains("not a regular file"));
    std::vector<std::string> problems;
    registry.discover(&problems);
    CHECK(std::count_if(problems.begin(), problems.end(),
                        [](auto& p) { return p.find("ebnn-fifo.so") != std::string::npos; }) == 1);
    std::filesystem::remove_all(dir);
}
