// Plugin entry of the nearest approximator: params block -> Options.
#include <memory>
#include <string>

#include <ebnn_plugin_schema.hpp>
#include <ebnn_plugin_version.hpp>

#include "ebnn/error.hpp"
#include "ebnn/plugin.hpp"
#include "nearest_model.hpp"

namespace {

std::unique_ptr<ebnn::Approximator> create(const ebnn::ApproximatorSpec& spec) {
    using namespace ebnn::nearest;
    const auto& p = spec.params;
    Options o;
    try {
        o.neighbors = p.at("neighbors").get<ebnn::Index>();
        o.weighting = p.at("weighting").get<std::string>() == "none" ? Weighting::none : Weighting::inverse_distance;
        o.distance_power = p.at("distance_power").get<double>();
        o.distance_epsilon = p.at("distance_epsilon").get<double>();
        const auto& scale = p.at("input_scale");
        o.input_scale.resize(static_cast<ebnn::Index>(scale.size()));
        for (std::size_t j = 0; j < scale.size(); ++j) o.input_scale[static_cast<ebnn::Index>(j)] = scale[j].get<double>();
        o.slope_use = p.at("slope_use").get<std::string>() == "full" ? SlopeUse::full : SlopeUse::alpha_scaled;
        o.report_loss = p.at("report_loss").get<bool>();
        o.prior_radius = p.at("prior_radius").get<double>();
        o.prior_value = p.at("prior_value").get<double>();
    } catch (const nlohmann::json::exception& e) {
        throw ebnn::ConfigError(std::string("nearest parameters: malformed (validate against the schema first): ") +
                                e.what());
    }
    if (o.input_scale.size() != 0 && o.input_scale.size() != spec.input_dim)
        throw ebnn::ConfigError("nearest parameters: at /input_scale: expected " + std::to_string(spec.input_dim) +
                                " entries (one per input) or none, got " + std::to_string(o.input_scale.size()));
    return std::make_unique<NearestModel>(spec.input_dim, spec.output_dim, std::move(o));
}

}  // namespace

EBNN_APPROXIMATOR_PLUGIN("nearest", ebnn_plugin_build::version,
                         "Memory-based approximator: first-order Taylor expansion from the k nearest stored points",
                         ebnn_plugin_schema::text, create)
