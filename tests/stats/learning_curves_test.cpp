// read_learning_curves (ebnn plot's data): per variant and episode the mean
// over runs with its interval, variants in config order, columns found by
// name; a folder that is not a run folder or a bad row is refused by name.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "ebnn/error.hpp"
#include "ebnn/experiment/learning_curves.hpp"

using namespace ebnn;
using namespace ebnn::experiment;
namespace fs = std::filesystem;

namespace {

struct Folder {
    fs::path path = fs::temp_directory_path() / ("ebnn-stats-curves-" + std::to_string(::getpid()));
    Folder() {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~Folder() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    void write(const std::string& name, const std::string& text) const { std::ofstream(path / name) << text; }
};

// Two variants x two seeds x two episodes, with a column the reader does not know.
constexpr const char* kEpisodes =
    "variant,seed,episode,steps,return,test_success,test_mean_steps,mean_alpha,seconds,extra\n"
    "\"ebnn, LOB*\",1,1,10,1,0.2,30,0.5,0.1,x\n"
    "\"ebnn, LOB*\",1,2,10,1,0.6,20,0.4,0.1,x\n"
    "\"ebnn, LOB*\",2,1,10,1,0.4,40,0.3,0.1,x\n"
    "\"ebnn, LOB*\",2,2,10,1,0.8,10,0.2,0.1,x\n"
    "induction,1,1,10,1,0.0,50,0,0.1,x\n"
    "induction,1,2,10,1,0.1,50,0,0.1,x\n"
    "induction,2,1,10,1,0.0,50,0,0.1,x\n"
    "induction,2,2,10,1,0.3,45,0,0.1,x\n";

}  // namespace

TEST_CASE("learning curves: means over runs per episode, variants in config order") {
    Folder f;
    f.write("episodes.csv", kEpisodes);
    f.write("config.resolved.json",
            R"({"name": "demo", "description": "two variants", "variants": [{"name": "induction"}, {"name": "ebnn, LOB*"}]})");
    const auto curves = read_learning_curves(f.path, CurveMetric::test_success);
    CHECK(curves.experiment == "demo");
    CHECK(curves.description == "two variants");
    REQUIRE(curves.curves.size() == 2);
    CHECK(curves.curves[0].variant == "induction");
    const auto& ebnn = curves.curves[1];
    CHECK(ebnn.variant == "ebnn, LOB*");
    REQUIRE(ebnn.points.size() == 2);
    CHECK(ebnn.points[0].episode == 1);
    CHECK(ebnn.points[0].runs == 2);
    CHECK(ebnn.points[0].mean == Approx(0.3));
    CHECK(ebnn.points[1].mean == Approx(0.7));
    CHECK(ebnn.points[1].ci95.lo == Approx(0.6));  // two runs: resamples give 0.6, 0.7 or 0.8
    CHECK(ebnn.points[1].ci95.hi == Approx(0.8));
    CHECK(read_learning_curves(f.path, CurveMetric::steps).curves[1].points[1].mean == Approx(15));
    CHECK(read_learning_curves(f.path, CurveMetric::alpha).curves[1].points[0].mean == Approx(0.4));
}

TEST_CASE("learning curves without config.resolved.json: names from the folder and the rows") {
    Folder f;
    f.write("episodes.csv", kEpisodes);
    const auto curves = read_learning_curves(f.path, CurveMetric::test_success);
    CHECK(curves.experiment == f.path.filename().string());
    REQUIRE(curves.curves.size() == 2);
    CHECK(curves.curves[0].variant == "ebnn, LOB*");  // order of appearance
}

TEST_CASE("learning curves refuse what is not a run folder, naming it") {
    Folder f;
    CHECK_THROWS_WITH(read_learning_curves(f.path / "missing", CurveMetric::test_success),
                      Catch::Contains("missing: not a run folder"));
    CHECK_THROWS_WITH(read_learning_curves(f.path, CurveMetric::test_success),
                      Catch::Contains("not a run folder (no episodes.csv"));
    f.write("episodes.csv", "variant,seed,episode,test_success\nx,1,1,0.5\nx,1,2,oops\n");
    CHECK_THROWS_WITH(read_learning_curves(f.path, CurveMetric::test_success),
                      Catch::Contains("episodes.csv: line 3: 'oops' is not a number"));
    CHECK_THROWS_WITH(read_learning_curves(f.path, CurveMetric::steps),
                      Catch::Contains("episodes.csv: line 1: no column 'test_mean_steps'"));
    f.write("episodes.csv", "variant,seed,episode,test_success\nx,1,1\n");
    CHECK_THROWS_WITH(read_learning_curves(f.path, CurveMetric::test_success), Catch::Contains("line 2: 3 fields"));
    CHECK_THROWS_AS(curve_metric("reward"), Error);
}
