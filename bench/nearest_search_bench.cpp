// ebnn-nearest-search-bench: exact k-nearest-neighbour queries of the nearest
// plugin's NeighbourIndex (k-d tree, linear scan, and the plugin's default
// policy), on the data bench/knn_peer.py times scikit-learn's KDTree,
// BallTree and brute force on. bench/nearest_search.sh runs both side by side.
//
//   ebnn-nearest-search-bench [--dims 4,46] [--sizes 1000,10000,100000] [--k 3]
//       [--queries 1000] [--seconds 0.3] [--data-dir DIR] [--csv FILE]
//
// Data sets per (dims, n): "uniform" (points and queries uniform in [0,1]^d)
// and "manifold" (d sensor-like values that are smooth functions of 3 hidden
// variables, like a robot's percepts of its pose). With --data-dir each set is
// written as raw little-endian float64 (DIR/<set>-<d>-<n>.points: d x n
// column-major, .queries: d x q) for the peer.
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "../plugins/nearest/neighbour_index.hpp"
#include "ebnn/random.hpp"
#include "guarded_main.hpp"
#include "measure.hpp"

namespace {

using namespace ebnn;

struct DataSet {
    std::string name;
    Matrix points, queries;
};

Matrix uniform(Rng& rng, Index d, Index n) {
    Matrix X(d, n);
    for (Index i = 0; i < X.size(); ++i) X.data()[i] = rng.uniform(0.0, 1.0);
    return X;
}

// x_j = sin(a_j . z + b_j), z uniform in [0,1]^3: a 3-dimensional surface in d dimensions.
struct Manifold {
    Matrix A;
    Vector b;
    Manifold(Rng& rng, Index d) : A(d, 3), b(d) {
        for (Index i = 0; i < A.size(); ++i) A.data()[i] = rng.uniform(-3.0, 3.0);
        for (Index j = 0; j < d; ++j) b[j] = rng.uniform(0.0, 6.28);
    }
    Matrix sample(Rng& rng, Index n) const {
        Matrix X = (A * uniform(rng, 3, n)).colwise() + b;
        return X.array().sin().matrix();
    }
};

DataSet make_set(const std::string& name, Index d, Index n, Index q, std::uint64_t seed) {
    Rng rng(seed);
    if (name == "uniform") return {name, uniform(rng, d, n), uniform(rng, d, q)};
    const Manifold m(rng, d);
    DataSet s{name, m.sample(rng, n), Matrix()};
    s.queries = m.sample(rng, q);
    return s;
}

void write_raw(const std::string& path, const Matrix& X) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(X.data()), static_cast<std::streamsize>(X.size() * sizeof(double)));
    if (!out) throw std::runtime_error("cannot write " + path);
}

int run(int argc, char** argv) {
    CLI::App app{"Exact k-nearest-neighbour queries: the nearest plugin's index"};
    std::vector<Index> dims{4, 46}, sizes{1000, 10000, 100000};
    Index k = 3, queries = 1000;
    double seconds = 0.3;
    std::string data_dir, csv_path;
    app.add_option("--dims", dims)->delimiter(',');
    app.add_option("--sizes", sizes)->delimiter(',');
    app.add_option("--k", k);
    app.add_option("--queries", queries);
    app.add_option("--seconds", seconds, "Time budget per cell (CPU time)");
    app.add_option("--data-dir", data_dir, "Write each data set here for bench/knn_peer.py");
    app.add_option("--csv", csv_path);
    CLI11_PARSE(app, argc, argv);

    using Mode = nearest::SearchPolicy::Mode;
    const nearest::SearchPolicy tree{Mode::tree}, scan{Mode::scan}, plugin{};
    const std::pair<const char*, nearest::SearchPolicy> methods[] = {{"tree", tree}, {"scan", scan}, {"plugin", plugin}};
    std::string csv = "set,dims,points,method,query_ns,build_ms\n";
    fmt::print("{:<9} {:>4} {:>7} {:>7} {:>12} {:>10}\n", "set", "dims", "points", "method", "ns/query", "build ms");
    for (const char* set_name : {"uniform", "manifold"})
        for (const Index d : dims)
            for (const Index n : sizes) {
                const DataSet data = make_set(set_name, d, n, queries, 1995 + static_cast<std::uint64_t>(d * 7 + n));
                if (!data_dir.empty()) {
                    const auto stem = fmt::format("{}/{}-{}-{}", data_dir, set_name, d, n);
                    write_raw(stem + ".points", data.points);
                    write_raw(stem + ".queries", data.queries);
                }
                for (const auto& [method, policy] : methods) {
                    nearest::NeighbourIndex index(Vector::Ones(d), policy);
                    const double b0 = bench::now(bench::Clock::cpu);
                    index.assign(data.points, 0);
                    const double build_ms = 1e3 * (bench::now(bench::Clock::cpu) - b0);
                    nearest::Neighbours found;
                    double sink = 0.0;
                    const auto m = bench::measure(
                        [&] {
                            for (Index c = 0; c < data.queries.cols(); ++c) {
                                index.search(data.queries.col(c), k, found);
                                sink += found.dist2(0);
                            }
                        },
                        static_cast<long>(data.queries.cols()), bench::Budget{seconds, 15, 3, bench::Clock::cpu});
                    if (!std::isfinite(sink)) throw std::runtime_error("non-finite distance");
                    fmt::print("{:<9} {:>4} {:>7} {:>7} {:>12.0f} {:>10.2f}\n", set_name, d, n, method, m.median_ns,
                               build_ms);
                    csv += fmt::format("{},{},{},{},{:.1f},{:.3f}\n", set_name, d, n, method, m.median_ns, build_ms);
                }
            }
    if (!csv_path.empty()) std::ofstream(csv_path) << csv;
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return ebnn::bench::guarded_main("ebnn-nearest-search-bench", run, argc, argv); }
