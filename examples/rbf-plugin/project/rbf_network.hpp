#pragma once
// A Gaussian radial-basis-function network, y(x) = W phi(x) + b with
// phi_m(x) = exp(-|x - c_m|^2 / (2 sigma^2)).
//
// Both the values and the input slopes are linear in (W, b):
//   dy/dx = W D(x),  D_mj(x) = phi_m(x) (c_mj - x_j) / sigma^2,
// so fitting values and slopes together is one linear least-squares problem,
// solved exactly through its ridge-regularised normal equations. That makes
// fit() deterministic and free of learning rates and epochs.
#include <cstdint>
#include <string>

#include <ebnn/approximator.hpp>

namespace rbf {

enum class CentreSelection { sample, kmeans };

struct Settings {
    ebnn::Index centres = 24;
    double width = 0.5;
    double ridge = 1e-6;
    CentreSelection selection = CentreSelection::kmeans;
    int kmeans_iterations = 8;
};

class RbfNetwork final : public ebnn::Approximator {
public:
    RbfNetwork(ebnn::Index input_dim, ebnn::Index output_dim, Settings settings, std::uint64_t seed);

    ebnn::Index input_dim() const override { return input_dim_; }
    ebnn::Index output_dim() const override { return output_dim_; }
    void predict_batch(ebnn::ConstMatrixRef X, ebnn::MatrixRef Y) const override;
    void predict_one(ebnn::ConstVectorRef x, ebnn::VectorRef y) const override;
    void vjp(ebnn::ConstVectorRef x, ebnn::ConstVectorRef v, ebnn::VectorRef out) const override;
    void predict_and_vjp(ebnn::ConstVectorRef x, ebnn::ConstVectorRef v, ebnn::VectorRef y,
                         ebnn::VectorRef out) const override;
    void jacobian(ebnn::ConstVectorRef x, ebnn::MatrixRef J) const override;

    bool supports_slopes() const override { return true; }
    ebnn::FitReport fit(const ebnn::TrainingSet& data) override;
    void save(std::ostream& out) const override;
    void load(std::istream& in) override;

private:
    double unit(ebnn::Index m, ebnn::ConstVectorRef x) const;
    ebnn::Matrix choose_centres(const ebnn::Matrix& inputs, std::uint64_t seed) const;

    ebnn::Index input_dim_, output_dim_;
    Settings settings_;
    std::uint64_t seed_;
    double inv_two_var_, inv_var_;  // 1 / (2 sigma^2), 1 / sigma^2
    // Learned state (what save() writes). Untrained: no units, zero bias.
    ebnn::Matrix centres_;   // input_dim x M
    ebnn::Matrix weights_;   // output_dim x M
    ebnn::Vector bias_;      // output_dim
    std::uint64_t fits_ = 0; // fit() calls so far: each draws its own centre seed
};

}  // namespace rbf
