#include "ebnn/error.hpp"

namespace ebnn {

// Out-of-line key functions: the vtables and type_info of the error family
// are emitted here, in libebnn_api, and nowhere else (see error.hpp).
Error::~Error() = default;
ConfigError::~ConfigError() = default;
PluginError::~PluginError() = default;
ModelFileError::~ModelFileError() = default;
NumericalError::~NumericalError() = default;
DimensionError::~DimensionError() = default;

void rethrow_with_prefix(const Error& e, const std::string& prefix) {
    const std::string message = prefix + e.what();
    if (dynamic_cast<const ConfigError*>(&e)) throw ConfigError(message);
    if (dynamic_cast<const PluginError*>(&e)) throw PluginError(message);
    if (dynamic_cast<const ModelFileError*>(&e)) throw ModelFileError(message);
    if (dynamic_cast<const NumericalError*>(&e)) throw NumericalError(message);
    if (dynamic_cast<const DimensionError*>(&e)) throw DimensionError(message);
    throw Error(message);
}

}  // namespace ebnn
