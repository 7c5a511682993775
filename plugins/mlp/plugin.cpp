// The plugin entry of `mlp`: factory and embedded parameter schema.
#include <ebnn_plugin_schema.hpp>
#include <ebnn_plugin_version.hpp>

#include "ebnn/plugin.hpp"
#include "mlp_model.hpp"

namespace {

std::unique_ptr<ebnn::Approximator> create(const ebnn::ApproximatorSpec& spec) {
    return std::make_unique<ebnn::mlp::MlpApproximator>(spec);
}

}  // namespace

EBNN_APPROXIMATOR_PLUGIN("mlp", ebnn_plugin_build::version,
                         "Fully connected network fitted to values and slopes (Tangent-Prop)",
                         ebnn_plugin_schema::text, create)
