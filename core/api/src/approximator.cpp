#include "ebnn/approximator.hpp"

namespace ebnn {

// The key function: Approximator's vtable and type_info live in the core.
Approximator::~Approximator() = default;

}  // namespace ebnn
