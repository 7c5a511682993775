// Plugin entry of the xavier environment.
#include <memory>

#include <ebnn_plugin_schema.hpp>
#include <ebnn_plugin_version.hpp>

#include "ebnn/plugin.hpp"
#include "xavier.hpp"

namespace {

std::unique_ptr<ebnn::Environment> create(const nlohmann::json& params) {
    return std::make_unique<ebnn::xavier::XavierWorld>(ebnn::xavier::Params::from_json(params));
}

}  // namespace

EBNN_ENVIRONMENT_PLUGIN("xavier", ebnn_plugin_build::version,
                        "Simulated Xavier task (Thrun 1995, Sec. 4.2): servo to a marker with sonar, laser and camera",
                        ebnn_plugin_schema::text, create)
