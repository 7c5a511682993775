#include "cup/config.hpp"

#include <set>

#include "ebnn/arbitration.hpp"
#include "ebnn/error.hpp"
#include "ebnn/json_schema.hpp"

#include <cup_schema.hpp>

namespace ebnn::cup {

namespace fs = std::filesystem;

const nlohmann::json& config_schema() {
    static const nlohmann::json schema = parse_json(schema_file::text, "cup.schema.json");
    return schema;
}

namespace {
NetSpec net_spec(const nlohmann::json& j) { return {j.at("approximator").get<std::string>(), j.at("params")}; }
fs::path resolve(const fs::path& base, const std::string& p) { return fs::path(p).is_absolute() ? fs::path(p) : base / p; }
}  // namespace

CupConfig parse_config(const nlohmann::json& config, const fs::path& base_dir, const std::string& context) {
    const auto& schema = config_schema();
    validate_json(config, schema, context);
    const nlohmann::json j = with_defaults(config, schema);
    validate_json(j, schema, context + " (with defaults)");

    CupConfig c;
    c.resolved = j;
    c.seed = j.at("seed").get<std::uint64_t>();
    c.output_dir = j.at("output_dir").get<std::string>();
    for (const auto& p : j.at("plugin_path")) c.plugin_path.push_back(resolve(base_dir, p.get<std::string>()));

    const auto& ebl = j.at("ebl");
    c.rules = resolve(base_dir, ebl.at("rules").get<std::string>());
    for (const auto& p : ebl.at("faulty_rules")) c.faulty_rules.push_back(resolve(base_dir, p.get<std::string>()));
    c.check_objects = ebl.at("check_objects").get<std::size_t>();
    c.resolved["ebl"]["rules"] = c.rules.string();
    for (std::size_t i = 0; i < c.faulty_rules.size(); ++i) c.resolved["ebl"]["faulty_rules"][i] = c.faulty_rules[i].string();

    const auto& data = j.at("data");
    c.positive_fraction = data.at("positive_fraction").get<double>();
    c.test_examples = data.at("test_examples").get<std::size_t>();

    const auto& dt = j.at("domain_theory");
    c.domain_theory.network = net_spec(dt.at("network"));
    if (!dt.at("positive_fraction").is_null()) c.domain_theory.positive_fraction = dt.at("positive_fraction").get<double>();
    c.strong_examples = dt.at("strong_examples").get<std::size_t>();
    c.weak_examples = dt.at("weak_examples").get<std::size_t>();
    c.target_net = net_spec(j.at("target").at("network"));

    const auto& ex = j.at("experiment");
    for (const auto& n : ex.at("n_values")) c.n_values.push_back(n.get<std::size_t>());
    c.repeats = ex.at("repeats").get<int>();
    c.first_repeat = ex.at("first_repeat").get<int>();
    c.chain_example = ex.at("chain_example").get<int>();

    std::set<std::string> names;
    for (std::size_t i = 0; i < ex.at("scenarios").size(); ++i) {
        const auto& s = ex.at("scenarios")[i];
        const std::string where = context + ": at /experiment/scenarios/" + std::to_string(i);
        Scenario scenario{s.at("name").get<std::string>(), s.at("theory").get<std::string>(),
                          read_arbitration(s.at("arbitration"), where + "/arbitration"), s.at("arbitration"), {}};
        const bool from_rules = scenario.theory == "rules";
        if (from_rules != s.contains("rules"))
            throw ConfigError(where + (from_rules ? ": theory \"rules\" needs \"rules\", the rule file to train the "
                                                    "networks from"
                                                  : "/rules: only a scenario with theory \"rules\" takes a rule file"));
        if (from_rules) {
            scenario.rules = resolve(base_dir, s.at("rules").get<std::string>());
            c.resolved["experiment"]["scenarios"][i]["rules"] = scenario.rules.string();
        }
        if (!names.insert(scenario.name).second)
            throw ConfigError(where + "/name: scenario name \"" + scenario.name + "\" is used twice");
        c.scenarios.push_back(std::move(scenario));
    }
    return c;
}

ArbitrationSettings read_arbitration(const nlohmann::json& block, const std::string& where) {
    using Policy = ArbitrationSettings::Policy;
    auto number = [&](const char* key) {
        if (!block.contains(key) || !block[key].is_number())
            throw ConfigError(where + ": at /" + key + ": expected a number");
        return block[key].get<double>();
    };
    if (!block.is_object() || !block.contains("policy") || !block["policy"].is_string())
        throw ConfigError(where + ": at /policy: expected one of \"lob*\", \"static\", \"induction\"");
    const auto policy = block["policy"].get<std::string>();
    ArbitrationSettings s;
    if (policy == "lob*") s = {Policy::lob_star, number("delta_max"), 0.0};
    else if (policy == "static") s = {Policy::static_alpha, 0.0, number("alpha")};
    else if (policy == "induction") s = {Policy::induction, 0.0, 0.0};
    else
        throw ConfigError(where + ": at /policy: expected one of \"lob*\", \"static\", \"induction\", got \"" +
                          policy + "\"");
    (void)make_arbitration(s, where);  // its range checks, now rather than mid-run
    return s;
}

CupConfig load_config(const fs::path& file) {
    return parse_config(load_json_file(file), file.parent_path(), file.string());
}

}  // namespace ebnn::cup
