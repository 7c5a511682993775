#pragma once
// The activations a layer may have. Apart from network.hpp, so that
// batch_passes.hpp can name them without including Eigen.
#include <cstdint>

namespace ebnn::mlp {

enum class Activation : std::uint8_t { linear = 0, sigmoid = 1, tanh = 2 };

}  // namespace ebnn::mlp
