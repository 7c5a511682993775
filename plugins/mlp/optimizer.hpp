#pragma once
// First-order optimizers over one flat parameter vector.
#include <memory>

#include "ebnn/types.hpp"

namespace ebnn::mlp {

struct OptimizerOptions {
    enum class Kind { sgd, adam } kind = Kind::adam;
    double learning_rate = 0.01;
    double momentum = 0.9;  ///< sgd
    double beta1 = 0.9, beta2 = 0.999, epsilon = 1e-8;  ///< adam
};

class Optimizer {
public:
    virtual ~Optimizer() = default;
    /// theta <- theta - step(grad). Allocation-free after construction.
    virtual void step(Vector& theta, const Vector& grad) = 0;
    /// Back to zero state, as if just made (lets a model reuse one across fits).
    virtual void reset() = 0;
    virtual Index size() const = 0;
};

/// A fresh optimizer (zero state) for `size` parameters.
std::unique_ptr<Optimizer> make_optimizer(const OptimizerOptions& options, Index size);

}  // namespace ebnn::mlp
