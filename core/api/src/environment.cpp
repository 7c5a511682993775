#include "ebnn/environment.hpp"

namespace ebnn {

// The key function: Environment's vtable and type_info live in the core.
Environment::~Environment() = default;

}  // namespace ebnn
