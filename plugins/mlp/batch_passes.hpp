#pragma once
// The batched derivative passes behind vjp_batch and jacobian_batch, on
// plain column-major arrays.
//
// Their columns need only agree with the per-example passes up to rounding
// (DifferentiableModel::vjp_batch_exact), so they, and nothing else in the
// plugin, may use wider vectors and fused multiply-adds: batch_passes.inl
// is compiled twice, for the x86-64 baseline and for AVX2 with FMA, and the
// copy the CPU can run is picked at run time. The AVX2 copy sees Eigen under
// another namespace name and includes no plugin header that uses Eigen, so
// no inline function or template is compiled for two targets under one name
// (a test checks the object: cmake/CheckTargetCopy.cmake).
#include <cstddef>

#include "activation_kind.hpp"

namespace ebnn::mlp::batch {

/// A network in Network's layout (network.hpp): layer l's W_l (sizes[l+1] x
/// sizes[l], column-major) at params + offsets[l], then its b_l.
struct Net {
    int layers = 0;
    const std::ptrdiff_t* sizes = nullptr;    ///< layers + 1 entries
    const std::ptrdiff_t* offsets = nullptr;  ///< layers entries
    const double* params = nullptr;
    Activation hidden = Activation::sigmoid;
    Activation output = Activation::linear;
    std::ptrdiff_t max_width = 0;
    std::ptrdiff_t activations_size = 0;  ///< sizes[1] + ... + sizes[layers]
};

/// rows x cols, column j at data + j * stride.
struct In {
    const double* data;
    std::ptrdiff_t rows, cols, stride;
};
struct Out {
    double* data;
    std::ptrdiff_t rows, cols, stride;
};

/// Doubles of scratch either pass needs for n columns.
std::ptrdiff_t scratch_doubles(const Net& net, std::ptrdiff_t n);

/// out.col(i) = J(x_i)^T v_i: one forward and one backward pass over the batch.
void vjp(const Net& net, In X, In V, Out out, double* scratch);

/// out.col(i) = J(x_i) flattened column-major (output x input), the layout of
/// TrainingSet::slopes: one backward pass per output, or one forward tangent
/// pass per input, whichever is fewer.
void jacobian(const Net& net, In X, Out out, double* scratch);

/// The copy the dispatch above runs on this CPU: "avx2+fma" or "baseline".
const char* target();

/// The two copies, for the test that both agree with the per-example passes.
namespace baseline {
void vjp(const Net& net, In X, In V, Out out, double* scratch);
void jacobian(const Net& net, In X, Out out, double* scratch);
}  // namespace baseline
namespace avx2 {
/// False where the build has no AVX2 copy (not x86-64, or a compiler
/// without -mavx2 -mfma) or the CPU lacks AVX2 or FMA. Call the two passes
/// only where it is true (without a copy they throw; without the CPU's
/// support they would stop at the first AVX2 instruction).
bool available();
void vjp(const Net& net, In X, In V, Out out, double* scratch);
void jacobian(const Net& net, In X, Out out, double* scratch);
}  // namespace avx2

}  // namespace ebnn::mlp::batch
