#include "cases.hpp"

#include <set>

#include <nlohmann/json.hpp>

#include "ebnn/error.hpp"
#include "ebnn/json_schema.hpp"

namespace ebnn::bench {
namespace {

const nlohmann::json& member(const nlohmann::json& obj, const char* key, const std::string& where) {
    if (!obj.is_object() || !obj.contains(key))
        throw ConfigError(where + ": missing \"" + key + "\"");
    return obj.at(key);
}

long positive(const nlohmann::json& v, const std::string& where) {
    if (!v.is_number_integer() || v.get<long>() < 1)
        throw ConfigError(where + ": expected a positive integer, got " + v.dump());
    return v.get<long>();
}

double positive_number(const nlohmann::json& v, const std::string& where) {
    if (!v.is_number() || !(v.get<double>() > 0))
        throw ConfigError(where + ": expected a positive number, got " + v.dump());
    return v.get<double>();
}

}  // namespace

Cases load_cases(const std::filesystem::path& file) {
    const nlohmann::json j = load_json_file(file);
    const std::string f = file.string();
    Cases c;
    const auto& nets = member(j, "nets", f);
    if (!nets.is_array() || nets.empty()) throw ConfigError(f + ": /nets: expected a non-empty array");
    for (std::size_t i = 0; i < nets.size(); ++i) {
        const std::string at = f + ": /nets/" + std::to_string(i);
        const auto& n = nets[i];
        NetCase net;
        const auto& name = member(n, "name", at);
        if (!name.is_string()) throw ConfigError(at + "/name: expected a string");
        net.name = name.get<std::string>();
        net.input = positive(member(n, "input", at), at + "/input");
        net.hidden = positive(member(n, "hidden", at), at + "/hidden");
        net.output = positive(member(n, "output", at), at + "/output");
        c.nets.push_back(net);
    }
    const auto& batches = member(j, "batches", f);
    if (!batches.is_array() || batches.empty())
        throw ConfigError(f + ": /batches: expected a non-empty array");
    for (std::size_t i = 0; i < batches.size(); ++i)
        c.batches.push_back(positive(batches[i], f + ": /batches/" + std::to_string(i)));

    static const std::set<std::string> known{"forward", "vjp", "jacobian", "fit_minibatch", "fit_fullbatch"};
    const auto& ops = member(j, "ops", f);
    if (!ops.is_array()) throw ConfigError(f + ": /ops: expected an array");
    for (std::size_t i = 0; i < ops.size(); ++i) {
        if (!ops[i].is_string() || !known.count(ops[i].get<std::string>()))
            throw ConfigError(f + ": /ops/" + std::to_string(i) +
                              ": expected one of forward, vjp, jacobian, fit_minibatch, fit_fullbatch; got " + ops[i].dump());
        c.ops.push_back(ops[i].get<std::string>());
    }

    const auto& fit = member(j, "fit", f);
    c.fit.batch_size = positive(member(fit, "batch_size", f + ": /fit"), f + ": /fit/batch_size");
    const auto& opt = member(fit, "optimizer", f + ": /fit");
    if (opt != "adam" && opt != "sgd") throw ConfigError(f + ": /fit/optimizer: expected \"adam\" or \"sgd\"");
    c.fit.optimizer = opt.get<std::string>();
    c.fit.learning_rate = positive_number(member(fit, "learning_rate", f + ": /fit"), f + ": /fit/learning_rate");
    c.fit.slope_weight = positive_number(member(fit, "slope_weight", f + ": /fit"), f + ": /fit/slope_weight");

    const auto& t = member(j, "timing", f);
    c.budget.seconds = positive_number(member(t, "seconds_per_cell", f + ": /timing"), f + ": /timing/seconds_per_cell");
    c.quick_seconds = positive_number(member(t, "quick_seconds_per_cell", f + ": /timing"),
                                      f + ": /timing/quick_seconds_per_cell");
    c.budget.samples = static_cast<int>(positive(member(t, "samples_per_cell", f + ": /timing"), f + ": /timing/samples_per_cell"));
    c.budget.min_samples = static_cast<int>(positive(member(t, "min_samples", f + ": /timing"), f + ": /timing/min_samples"));
    const auto& seed = member(j, "seed", f);
    if (!seed.is_number_unsigned()) throw ConfigError(f + ": /seed: expected a non-negative integer");
    c.seed = seed.get<std::uint64_t>();
    return c;
}

}  // namespace ebnn::bench
