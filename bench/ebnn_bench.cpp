// ebnn-bench: time the `mlp` plugin, loaded by name through the registry and
// driven only through the public Approximator interface (what users call),
// on the cells of bench/cases.json. Prints a table; --csv writes the rows.
//
//   forward   predict_batch on the whole batch
//   vjp       one vjp_batch(X, V, Out) call on the batch, random cotangents v_i
//   jacobian  one jacobian_batch(X, Out) call on the batch (every full
//             output x input J_i, flattened, as a batched peer returns them)
//   fit_minibatch  fit() with epochs = 1 on values + slopes (alpha_i =
//             slope_weight), mini-batches of fit.batch_size, no validation
//             split (so no early stopping)
//   fit_fullbatch  the same with one batch of the whole set (one step)
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <string>

#include "cases.hpp"
#include "ebnn/error.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/training_set.hpp"
#include "guarded_main.hpp"
#include "measure.hpp"

namespace ebnn::bench {
namespace {

struct Row {
    std::string net, op;
    long batch = 0;
    Measurement m;
    std::string method;
};

Matrix uniform_matrix(Rng& rng, Index rows, Index cols, double lo, double hi) {
    Matrix M(rows, cols);
    for (Index j = 0; j < cols; ++j)
        for (Index i = 0; i < rows; ++i) M(i, j) = rng.uniform(lo, hi);
    return M;
}

Matrix normal_matrix(Rng& rng, Index rows, Index cols, double scale) {
    Matrix M(rows, cols);
    for (Index j = 0; j < cols; ++j)
        for (Index i = 0; i < rows; ++i) M(i, j) = scale * rng.normal();
    return M;
}

/// Parameters of the `mlp` plugin for `net`; only keys of its schema (the
/// registry rejects anything else). Scaling is off so both sides fit the
/// same raw-unit objective; validation_fraction 0 disables early stopping.
nlohmann::json mlp_params(const NetCase& net, const FitCase& fit, long batch_size) {
    return {{"hidden", {net.hidden}},
            {"hidden_activation", "sigmoid"},
            {"output_activation", "linear"},
            {"optimizer", fit.optimizer},
            {"learning_rate", fit.learning_rate},
            {"batch_size", batch_size},
            {"epochs", 1},
            {"validation_fraction", 0.0},
            {"scale_inputs", false},
            {"scale_outputs", false},
            {"warm_start", true}};
}

Measurement run_cell(Approximator& model, const std::string& op, Index n, Rng& rng,
                     const FitCase& fit, const Budget& budget) {
    const Index in = model.input_dim(), out = model.output_dim();
    const Matrix X = uniform_matrix(rng, in, n, 0.0, 1.0);
    if (op == "forward") {
        Matrix Y(out, n);
        return measure([&] { model.predict_batch(X, Y); }, n, budget);
    }
    if (op == "vjp") {
        const Matrix V = normal_matrix(rng, out, n, 1.0);
        Matrix G(in, n);
        return measure([&] { model.vjp_batch(X, V, G); }, n, budget);
    }
    if (op == "jacobian") {
        Matrix Js(out * in, n);
        return measure([&] { model.jacobian_batch(X, Js); }, n, budget);
    }
    // fit_minibatch, fit_fullbatch: the model was made with the batch size
    TrainingSet data;
    data.inputs = X;
    data.targets = normal_matrix(rng, out, n, 0.5);
    data.slopes = normal_matrix(rng, out * in, n, 0.1);
    data.slope_weights = Vector::Constant(n, fit.slope_weight);
    return measure([&] { model.fit(data); }, n, budget);
}

std::string csv_header() {
    return "side,net,batch,op,ns_per_example,min_ns_per_example,samples,calls,seconds,method\n";
}

/// How a cell's operation is done, for the combined table.
std::string method(const std::string& op, long fit_batch) {
    if (op == "forward") return "predict_batch";
    if (op == "vjp") return "vjp_batch";
    if (op == "jacobian") return "jacobian_batch";
    return fmt::format("fit epochs=1 batch_size={}", fit_batch);
}

std::string csv_row(const Row& r) {
    return fmt::format("ebnn,{},{},{},{:.3f},{:.3f},{},{},{:.4f},{}\n", r.net, r.batch, r.op, r.m.median_ns,
                       r.m.min_ns, r.m.samples, r.m.calls, r.m.seconds, r.method);
}

int run(int argc, char** argv) {
    CLI::App app{"ebnn-bench: time the mlp plugin through the public Approximator interface"};
    std::string cases_file = EBNN_BENCH_CASES;
    std::string csv_file;
    std::string filter;
    std::vector<std::string> plugin_path;
    bool quick = false;
    double seconds = 0.0;
    std::string clock = "cpu";
    app.add_option("--cases", cases_file, "Cells to measure (JSON)")->check(CLI::ExistingFile);
    app.add_option("--csv", csv_file, "Also write the rows as CSV to this file");
    app.add_flag("--quick", quick, "Short budget per cell (timing.quick_seconds_per_cell)");
    app.add_option("--seconds", seconds, "Timed seconds per cell (overrides the cases file)")
        ->check(CLI::PositiveNumber);
    app.add_option("--clock", clock, "cpu: process CPU time (default; ignores other jobs' load), wall: wall time")
        ->check(CLI::IsMember({"cpu", "wall"}));
    app.add_option("--filter", filter, "Only cells whose 'net/batch/op' contains this text");
    app.add_option("--plugin-path", plugin_path, "Extra folders to search for plugins first");
    CLI11_PARSE(app, argc, argv);

    Cases cases = load_cases(cases_file);
    Budget budget = cases.budget;
    if (quick) budget.seconds = cases.quick_seconds;
    if (seconds > 0) budget.seconds = seconds;
    budget.clock = clock == "wall" ? Clock::wall : Clock::cpu;

    std::vector<std::filesystem::path> dirs(plugin_path.begin(), plugin_path.end());
    PluginRegistry registry(dirs);
    const PluginInfo& info = registry.info("mlp");
    std::cout << fmt::format("ebnn-bench: plugin mlp {} ({}), {:.3g} {} s per cell, median ns per example\n",
                             info.version, info.file.string(), budget.seconds, clock);
    std::cout << fmt::format("{:<14} {:>6} {:<14} {:>12} {:>12} {:>8}\n", "net", "batch", "op",
                             "ns/example", "min ns/ex", "samples");
    std::cout << std::flush;

    std::ofstream csv;
    if (!csv_file.empty()) {
        csv.open(csv_file);
        if (!csv) throw ConfigError("cannot write " + csv_file);
        csv << csv_header();
    }
    for (const NetCase& net : cases.nets) {
        for (const long batch : cases.batches) {
            for (const std::string& op : cases.ops) {
                const std::string key = fmt::format("{}/{}/{}", net.name, batch, op);
                if (!filter.empty() && key.find(filter) == std::string::npos) continue;
                // A fresh model per cell: fit cells must not see earlier fits.
                ApproximatorSpec spec;
                spec.input_dim = net.input;
                spec.output_dim = net.output;
                const long fit_batch = op == "fit_fullbatch" ? batch : cases.fit.batch_size;
                spec.params = mlp_params(net, cases.fit, fit_batch);
                spec.seed = derive_seed(cases.seed, "weights/" + net.name);
                auto model = registry.create_approximator("mlp", spec, "ebnn-bench: " + net.name);
                Rng rng(derive_seed(cases.seed, "data/" + key));
                Row row{net.name, op, batch, run_cell(*model, op, batch, rng, cases.fit, budget),
                        method(op, fit_batch)};
                std::cout << fmt::format("{:<14} {:>6} {:<14} {:>12.1f} {:>12.1f} {:>8}\n", row.net,
                                         row.batch, row.op, row.m.median_ns, row.m.min_ns, row.m.samples)
                          << std::flush;
                if (csv) csv << csv_row(row) << std::flush;
            }
        }
    }
    return 0;
}

}  // namespace
}  // namespace ebnn::bench

int main(int argc, char** argv) { return ebnn::bench::guarded_main("ebnn-bench", ebnn::bench::run, argc, argv); }
