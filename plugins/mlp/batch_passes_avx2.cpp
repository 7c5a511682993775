// The batched passes compiled with -mavx2 -mfma (plugins/mlp/CMakeLists.txt).
// Eigen is renamed before it is included, so its templates here have other
// names than the baseline's; batch_passes.inl includes no plugin header that
// uses Eigen. Either sharing a name would let the linker keep one copy of
// it, the AVX2 one perhaps, for the whole plugin.
#ifdef EIGEN_CORE_H
#error "Eigen is included before its renaming (a precompiled or forced header?)"
#endif
#define Eigen ebnn_mlp_avx2_Eigen
#define EBNN_MLP_BATCH_TARGET avx2
#include "batch_passes.inl"
