#include "ebnn/transition_derivatives.hpp"

namespace ebnn {

// The key function: DifferentiableEnvironment's vtable and type_info live in
// the core, so the cross-cast below finds a plugin's implementation.
DifferentiableEnvironment::~DifferentiableEnvironment() = default;

const DifferentiableEnvironment* transition_derivatives_of(const Environment& env) {
    return dynamic_cast<const DifferentiableEnvironment*>(&env);
}

}  // namespace ebnn
