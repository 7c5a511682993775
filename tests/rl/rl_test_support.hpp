#pragma once
// Helpers shared by the RL tests: temporary folders and config files.
#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "ebnn/experiment/config.hpp"
#include "ebnn/registry.hpp"

namespace ebnn::test {

/// A fresh folder under the system temp dir, removed when the object dies.
class TempDir {
public:
    TempDir() {
        static std::atomic<int> counter{0};
        path_ = std::filesystem::temp_directory_path() /
                ("ebnn-rl-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

inline std::filesystem::path write_json(const std::filesystem::path& file, const nlohmann::json& j) {
    std::ofstream(file) << j.dump(2);
    return file;
}

/// The message of the E that loading `config` from `dir`/exp.json throws,
/// with the test plugins; fails the test if another error or none is thrown.
template <class E>
std::string load_error_in(const std::filesystem::path& dir, const nlohmann::json& config) {
    const auto file = write_json(dir / "exp.json", config);
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    try {
        experiment::load_experiment(file, registry);
    } catch (const E& e) {
        return e.what();
    } catch (const std::exception& e) {
        FAIL("wrong exception type: " << e.what());
    }
    FAIL("config was accepted");
    return {};
}

/// The same, from a temporary folder of its own.
template <class E>
std::string load_error(const nlohmann::json& config) {
    TempDir dir;
    return load_error_in<E>(dir.path(), config);
}

}  // namespace ebnn::test
