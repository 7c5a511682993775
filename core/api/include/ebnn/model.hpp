#pragma once
// A differentiable model: values and input derivatives.
//
// Contract for implementers:
//  * every const method is safe to call from several threads at once;
//  * outputs are written into caller-sized buffers (no hidden allocation on
//    the hot path);
//  * vjp(x, v) = v^T * J(x), where J(x) is the output_dim x input_dim Jacobian;
//  * the batched methods (predict_batch, vjp_batch) take one example per
//    column and, like the others, neither allocate per call nor keep state:
//    scratch memory is the caller's buffers or grow-only per-thread memory.
#include "ebnn/export.hpp"
#include "ebnn/types.hpp"

namespace ebnn {

class EBNN_API DifferentiableModel {
public:
    virtual ~DifferentiableModel();  // defined in the core: see export.hpp

    virtual Index input_dim() const = 0;
    virtual Index output_dim() const = 0;

    /// Y (output_dim x n) = f(X) for X (input_dim x n).
    virtual void predict_batch(ConstMatrixRef X, MatrixRef Y) const = 0;

    /// out (input_dim) = J(x)^T v for v (output_dim).
    virtual void vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const = 0;

    /// Out.col(i) (input_dim) = J(X.col(i))^T V.col(i) for X (input_dim x n),
    /// V (output_dim x n), Out (input_dim x n); Out must not alias X or V.
    /// Default: vjp column by column. An override may pass the whole batch
    /// through matrix products, which sum in another order: then its columns
    /// agree with vjp's up to rounding, and vjp_batch_exact() says so.
    virtual void vjp_batch(ConstMatrixRef X, ConstMatrixRef V, MatrixRef Out) const;

    /// True when vjp_batch gives, column by column, bit for bit what vjp
    /// gives (the default loop). Callers whose results must not depend on how
    /// the work is batched (the Eq. 7 slopes of a run) batch only then.
    virtual bool vjp_batch_exact() const { return true; }

    /// y = f(x) and out = J(x)^T v in one pass. Override when the forward
    /// pass can be shared (chains call this on every stage).
    virtual void predict_and_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y,
                                 VectorRef out) const;

    /// J (output_dim x input_dim). Default: one VJP per output row.
    virtual void jacobian(ConstVectorRef x, MatrixRef J) const;

    /// Out.col(i) (output_dim * input_dim) = J(X.col(i)) flattened
    /// column-major, the layout of TrainingSet::slopes, for X (input_dim x
    /// n); Out must not alias X. Default: jacobian column by column (for
    /// tests and tools, like jacobian's default). An override that batches
    /// the passes says whether it keeps the bits, as for vjp_batch.
    virtual void jacobian_batch(ConstMatrixRef X, MatrixRef Out) const;

    /// True when jacobian_batch gives, column by column, bit for bit what
    /// jacobian gives (the default loop).
    virtual bool jacobian_batch_exact() const { return true; }

    /// y = f(x). Default: a batch of one.
    virtual void predict_one(ConstVectorRef x, VectorRef y) const;

    // Allocating, dimension-checked conveniences for tests, tools and
    // tutorials. Distinct names, so that overriding a virtual above never
    // hides them in a derived class.
    Vector predict(ConstVectorRef x) const;
    Matrix predict_many(ConstMatrixRef X) const;
    Vector vjp_at(ConstVectorRef x, ConstVectorRef v) const;
    Matrix vjp_many(ConstMatrixRef X, ConstMatrixRef V) const;
    Matrix jacobian_at(ConstVectorRef x) const;
    Matrix jacobian_many(ConstMatrixRef X) const;

protected:
    /// Throws DimensionError when x or v do not fit this model.
    void check_input(ConstVectorRef x) const;
};

}  // namespace ebnn
