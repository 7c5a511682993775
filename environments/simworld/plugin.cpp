// Plugin entry of the simworld environment.
#include <memory>

#include <ebnn_plugin_schema.hpp>
#include <ebnn_plugin_version.hpp>

#include "ebnn/plugin.hpp"
#include "simworld.hpp"

namespace {

std::unique_ptr<ebnn::Environment> create(const nlohmann::json& params) {
    return std::make_unique<ebnn::simworld::SimWorld>(ebnn::simworld::Params::from_json(params));
}

}  // namespace

EBNN_ENVIRONMENT_PLUGIN("simworld", ebnn_plugin_build::version,
                        "Simulated robot world (Thrun 1995, Fig. 12): reach a goal around an obstacle",
                        ebnn_plugin_schema::text, create)
