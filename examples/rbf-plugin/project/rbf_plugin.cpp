// The plugin entry of the rbf example: turns a validated params block into an
// RbfNetwork. The schema (rbf.schema.json) is embedded by ebnn_add_plugin.
#include <memory>

#include <ebnn/plugin.hpp>
#include <ebnn_plugin_schema.hpp>
#include <ebnn_plugin_version.hpp>

#include "rbf_network.hpp"

namespace {

std::unique_ptr<ebnn::Approximator> make_rbf(const ebnn::ApproximatorSpec& spec) {
    // The host has validated spec.params against the schema and filled in
    // every default, so .at() cannot miss and the ranges hold.
    const auto& p = spec.params;
    rbf::Settings s;
    s.centres = p.at("centres").get<ebnn::Index>();
    s.width = p.at("width").get<double>();
    s.ridge = p.at("ridge").get<double>();
    s.selection = p.at("centre_selection").get<std::string>() == "sample" ? rbf::CentreSelection::sample
                                                                           : rbf::CentreSelection::kmeans;
    s.kmeans_iterations = p.at("kmeans_iterations").get<int>();
    return std::make_unique<rbf::RbfNetwork>(spec.input_dim, spec.output_dim, s, spec.seed);
}

}  // namespace

EBNN_APPROXIMATOR_PLUGIN("rbf", ebnn_plugin_build::version,
                         "Gaussian RBF network; values and slopes by linear least squares",
                         ebnn_plugin_schema::text, make_rbf)
