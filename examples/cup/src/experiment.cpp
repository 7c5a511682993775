#include "cup/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "cup/domain_theory.hpp"
#include "cup/horn.hpp"
#include "ebnn/error.hpp"
#include "ebnn/hash.hpp"
#include "ebnn/random.hpp"

namespace ebnn::cup {

TestSet make_test_set(std::uint64_t seed, std::size_t n, double positive_fraction) {
    CupGenerator generator(seed, positive_fraction);
    TestSet test;
    test.inputs.resize(kInputCount, static_cast<Index>(n));
    test.codes.resize(static_cast<Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
        const CupObject o = generator.next();
        test.inputs.col(static_cast<Index>(i)) = encode(o);
        test.codes[static_cast<Index>(i)] = encode(is_cup(o));
        test.labels.push_back(is_cup(o));
    }
    return test;
}

Metrics evaluate(const DifferentiableModel& model, const TestSet& test) {
    Matrix y(1, test.inputs.cols());
    model.predict_batch(test.inputs, y);
    Metrics m;
    Index right = 0;
    for (Index i = 0; i < y.cols(); ++i) right += decode(y(0, i)) == test.labels[static_cast<std::size_t>(i)];
    m.accuracy = static_cast<double>(right) / static_cast<double>(y.cols());
    m.rms = std::sqrt((y.row(0).transpose() - test.codes).squaredNorm() / static_cast<double>(y.cols()));
    return m;
}

TrainingSet values_only(const std::vector<CupObject>& objects) {
    TrainingSet data;
    const auto n = static_cast<Index>(objects.size());
    data.inputs.resize(kInputCount, n);
    data.targets.resize(1, n);
    for (Index i = 0; i < n; ++i) {
        data.inputs.col(i) = encode(objects[static_cast<std::size_t>(i)]);
        data.targets(0, i) = encode(is_cup(objects[static_cast<std::size_t>(i)]));
    }
    return data;
}

std::uint64_t training_data_hash(const TrainingSet& data) {
    const auto bytes = [](const Matrix& m) {
        return std::string_view(reinterpret_cast<const char*>(m.data()), static_cast<std::size_t>(m.size()) * sizeof(double));
    };
    return fnv1a(bytes(data.targets), fnv1a(bytes(data.inputs)));
}

double add_explanation_slopes(TrainingSet& data, const DomainTheory& theory, const ArbitrationPolicy& policy) {
    data.allocate_slopes();
    double alpha_sum = 0.0;
    for (Index i = 0; i < data.size(); ++i) {
        const Explanation e = theory.explain(data.inputs.col(i), data.targets.col(i));  // explain
        data.slope(i) = theory.slope(data.inputs.col(i));                                 // analyze
        data.slope_weights[i] = policy.alpha(e.delta);                                    // LOB* / static
        alpha_sum += data.slope_weights[i];
    }
    return data.size() ? alpha_sum / static_cast<double>(data.size()) : 0.0;
}

const ResultRow& ExperimentResults::at(const std::string& method, std::size_t n) const {
    for (const auto& r : rows)
        if (r.method == method && r.n == n) return r;
    throw Error(fmt::format("no result for method \"{}\" at n = {}", method, n));
}

namespace {

Summary summarize(const std::vector<double>& v) {
    Summary s;
    if (v.empty()) return s;
    s.ci95 = experiment::bootstrap_mean_interval(v);
    for (double x : v) s.mean += x;
    s.mean /= static_cast<double>(v.size());
    if (v.size() > 1) {
        double ss = 0.0;
        for (double x : v) ss += (x - s.mean) * (x - s.mean);
        s.sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
    }
    return s;
}

struct Samples {
    std::vector<double> accuracy, rms, alpha;
    std::vector<RepeatResult> repeats;
    void add(const Metrics& m, double a) {
        accuracy.push_back(m.accuracy);
        rms.push_back(m.rms);
        alpha.push_back(a);
    }
    void add(const RepeatResult& r) {
        add(r.metrics, r.alpha);
        repeats.push_back(r);
    }
};

}  // namespace

std::string theory_label(const Scenario& scenario) {
    return scenario.theory == "rules" ? scenario.rules.filename().string() : scenario.theory;
}

ExperimentResults run_experiment(const CupConfig& config, PluginRegistry& registry, std::ostream* progress) {
    std::vector<std::string> methods{"backprop"};
    std::vector<std::unique_ptr<ArbitrationPolicy>> policies;
    bool need_strong = false, need_weak = false;
    // Theories trained from rule files, by label, in scenario order.
    std::vector<std::pair<std::string, TheoryConcepts>> rule_theories;
    const std::vector<std::string> features = feature_list();
    for (const auto& s : config.scenarios) {
        methods.push_back(s.name);
        policies.push_back(make_arbitration(s.arbitration, "scenario " + s.name));
        if (s.theory != "rules") {
            (s.theory == "strong" ? need_strong : need_weak) = true;
            continue;
        }
        const std::string label = theory_label(s);
        if (std::none_of(rule_theories.begin(), rule_theories.end(), [&](const auto& t) { return t.first == label; }))
            rule_theories.emplace_back(
                label, rule_concepts(std::make_shared<const HornTheory>(HornTheory::load(s.rules, features)),
                                     "scenario " + s.name + ": " + s.rules.string()));
    }
    const std::size_t n_max = *std::max_element(config.n_values.begin(), config.n_values.end());
    const TestSet test = make_test_set(derive_seed(config.seed, "test"), config.test_examples, config.positive_fraction);

    std::map<std::pair<std::string, std::size_t>, Samples> samples;
    std::map<std::string, Samples> theory_samples;
    for (int r = 0; r < config.repeats; ++r) {
        // Repeat k's seed depends on k alone (k - 1 keeps the seeds repeats 1, 2, ... always had).
        const int repeat = config.first_repeat + r;
        const std::uint64_t seed = derive_seed(config.seed, "repeat-" + std::to_string(repeat - 1));
        NeuralDomainTheory strong, weak;
        if (need_strong) {
            strong = train_domain_theory(registry, config.domain_theory, config.strong_examples,
                                         derive_seed(seed, "strong-theory"), "domain_theory (strong)");
            theory_samples["strong"].add(evaluate(*strong.chain, test), 0.0);
        }
        if (need_weak) {
            weak = train_domain_theory(registry, config.domain_theory, config.weak_examples,
                                       derive_seed(seed, "weak-theory"), "domain_theory (weak)");
            theory_samples["weak"].add(evaluate(*weak.chain, test), 0.0);
        }
        std::map<std::string, NeuralDomainTheory> from_rules;
        for (const auto& [label, concepts] : rule_theories) {
            // Trained like the strong theory, but on what the rules say.
            auto& t = from_rules[label] = train_domain_theory(registry, config.domain_theory, config.strong_examples,
                                                              derive_seed(seed, "rules-theory-" + label),
                                                              "domain_theory (" + label + ")", concepts);
            theory_samples[label].add(evaluate(*t.chain, test), 0.0);
        }
        const auto theory_of = [&](const Scenario& s) -> const NeuralDomainTheory& {
            return s.theory == "rules" ? from_rules.at(theory_label(s)) : s.theory == "strong" ? strong : weak;
        };
        CupGenerator generator(derive_seed(seed, "train"), config.positive_fraction);
        const auto pool = generator.draw(n_max);  // nested training sets: size n is the first n

        for (std::size_t n : config.n_values) {
            const std::vector<CupObject> objects(pool.begin(), pool.begin() + static_cast<std::ptrdiff_t>(n));
            const TrainingSet values = values_only(objects);
            // Same initial weights for every method at this (repeat, n).
            const ApproximatorSpec spec{kInputCount, 1, config.target_net.params,
                                        derive_seed(seed, "target-init-" + std::to_string(n))};
            const auto record = [&](const DifferentiableModel& f, const TrainingSet& data, double alpha) {
                return RepeatResult{repeat, evaluate(f, test), alpha, training_data_hash(data), spec.seed};
            };
            {
                auto f = registry.create_approximator(config.target_net.approximator, spec, "target");
                f->fit(values);
                samples[{"backprop", n}].add(record(*f, values, 0.0));
            }
            for (std::size_t k = 0; k < config.scenarios.size(); ++k) {
                const auto& scenario = config.scenarios[k];
                TrainingSet data = values;
                const double mean_alpha =
                    add_explanation_slopes(data, theory_of(scenario).domain_theory(), *policies[k]);
                auto f = registry.create_approximator(config.target_net.approximator, spec, "target");
                if (!f->supports_slopes())
                    throw ConfigError("target: approximator \"" + config.target_net.approximator +
                                      "\" does not fit slopes; EBNN needs one that does");
                f->fit(data);
                samples[{scenario.name, n}].add(record(*f, data, mean_alpha));
            }
        }
        if (progress)
            *progress << fmt::format("  repeat {} done ({}/{})\n", repeat, r + 1, config.repeats) << std::flush;
    }

    ExperimentResults results;
    for (const auto& method : methods)
        for (std::size_t n : config.n_values) {
            const auto& s = samples.at({method, n});
            results.rows.push_back(
                {method, n, summarize(s.accuracy), summarize(s.rms), summarize(s.alpha), s.repeats});
        }
    // The built-in theories first, then those from rule files in scenario order.
    std::vector<std::string> theories;
    for (const char* name : {"strong", "weak"})
        if (theory_samples.count(name)) theories.push_back(name);
    for (const auto& t : rule_theories) theories.push_back(t.first);
    for (const auto& name : theories) {
        const auto& s = theory_samples.at(name);
        results.theories.push_back({name, name == "weak" ? config.weak_examples : config.strong_examples,
                                    summarize(s.accuracy), summarize(s.rms)});
    }
    return results;
}

}  // namespace ebnn::cup
