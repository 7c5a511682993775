#pragma once
// The `mlp` approximator: a Network trained in standardised units, plus the
// same network with the scaling folded into its first and last layers, which
// is what the const (prediction and derivative) methods evaluate.
#include <nlohmann/json_fwd.hpp>

#include "ebnn/plugin.hpp"
#include "network.hpp"
#include "scaler.hpp"
#include "trainer.hpp"

namespace ebnn::mlp {

struct MlpOptions {
    std::vector<Index> hidden{8};
    Activation hidden_activation = Activation::sigmoid;
    Activation output_activation = Activation::linear;
    double init_scale = 1.0;
    TrainOptions training;
    double validation_fraction = 0.2;
    Index min_examples_for_validation = 10;
    bool scale_inputs = true;
    bool scale_outputs = true;
    bool warm_start = true;

    /// From a schema-validated params block; throws ConfigError.
    static MlpOptions from_json(const nlohmann::json& params);
};

class MlpApproximator final : public Approximator {
public:
    explicit MlpApproximator(const ApproximatorSpec& spec);

    Index input_dim() const override { return net_.input_dim(); }
    Index output_dim() const override { return net_.output_dim(); }
    void predict_batch(ConstMatrixRef X, MatrixRef Y) const override;
    void predict_one(ConstVectorRef x, VectorRef y) const override;
    void vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const override;
    void predict_and_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y,
                         VectorRef out) const override;
    /// The batched derivatives are matrix passes per chunk of columns, with
    /// AVX2 and FMA where the CPU has them (batch_passes.hpp): they agree
    /// with vjp and jacobian up to rounding.
    void vjp_batch(ConstMatrixRef X, ConstMatrixRef V, MatrixRef Out) const override;
    bool vjp_batch_exact() const override { return false; }
    void jacobian(ConstVectorRef x, MatrixRef J) const override;
    void jacobian_batch(ConstMatrixRef X, MatrixRef Out) const override;
    bool jacobian_batch_exact() const override { return false; }

    bool supports_slopes() const override { return true; }
    FitReport fit(const TrainingSet& data) override;
    void save(std::ostream& out) const override;
    void load(std::istream& in) override;

    const Network& network() const { return net_; }
    const Scaler& scaler() const { return scaler_; }

private:
    MlpOptions options_;
    Network net_;      // on standardised data
    Network initial_;  // what warm_start = false restarts from
    Scaler scaler_;
    Network folded_;   // net_ on raw data
    Rng split_rng_;
    Rng shuffle_rng_;
    bool fitted_ = false;  // weights have learned (fit or loaded): warm starts keep them
    // Reused across fits (grow-only): repeated fits on similar data allocate
    // no per-example buffers. The scaled copies are made only when scaling is on.
    TrainScratch scratch_;
    std::vector<Index> order_, validation_, training_;
    std::vector<double> subset_x_, subset_y_, scaled_x_, scaled_y_, scaled_s_;
};

}  // namespace ebnn::mlp
