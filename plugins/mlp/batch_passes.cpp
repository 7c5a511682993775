// Which copy of the batched passes runs (see batch_passes.hpp).
#include "batch_passes.hpp"

#include "ebnn/error.hpp"

namespace ebnn::mlp::batch {

#ifdef EBNN_MLP_AVX2_COPY
bool avx2::available() {
    static const bool yes = [] {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") != 0 && __builtin_cpu_supports("fma") != 0;
    }();
    return yes;
}
#else
bool avx2::available() { return false; }
void avx2::vjp(const Net&, In, In, Out, double*) { throw Error("mlp: this build has no AVX2 copy of vjp_batch"); }
void avx2::jacobian(const Net&, In, Out, double*) {
    throw Error("mlp: this build has no AVX2 copy of jacobian_batch");
}
#endif

// The third max_width x n buffer is jacobian's (vjp leaves it unused).
std::ptrdiff_t scratch_doubles(const Net& net, std::ptrdiff_t n) {
    return (net.activations_size + 3 * net.max_width) * n;
}

void vjp(const Net& net, In X, In V, Out out, double* scratch) {
    if (avx2::available()) return avx2::vjp(net, X, V, out, scratch);
    baseline::vjp(net, X, V, out, scratch);
}

void jacobian(const Net& net, In X, Out out, double* scratch) {
    if (avx2::available()) return avx2::jacobian(net, X, out, scratch);
    baseline::jacobian(net, X, out, scratch);
}

const char* target() { return avx2::available() ? "avx2+fma" : "baseline"; }

}  // namespace ebnn::mlp::batch
