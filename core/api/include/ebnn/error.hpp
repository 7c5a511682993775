#pragma once
// One exception family, so callers can tell bad input from bugs.
//
// These classes live in libebnn_api (EBNN_API, destructors defined in
// core/api/src/error.cpp): an exception a plugin throws is an object of the
// core's type, whose vtable stays valid whatever happens to the plugin.
#include <stdexcept>
#include <string>

#include "ebnn/export.hpp"

namespace ebnn {

struct EBNN_API Error : std::runtime_error {
    using std::runtime_error::runtime_error;
    ~Error() override;
};

/// A config or parameter block is malformed or violates its schema.
struct EBNN_API ConfigError : Error {
    using Error::Error;
    ~ConfigError() override;
};

/// A plugin cannot be found, loaded, or is of the wrong API version or kind.
struct EBNN_API PluginError : Error {
    using Error::Error;
    ~PluginError() override;
};

/// A model file is truncated, corrupt, or of an unknown format.
struct EBNN_API ModelFileError : Error {
    using Error::Error;
    ~ModelFileError() override;
};

/// NaN or infinity in data, a loss, or a prediction.
struct EBNN_API NumericalError : Error {
    using Error::Error;
    ~NumericalError() override;
};

/// Dimensions of two composed pieces do not fit.
struct EBNN_API DimensionError : Error {
    using Error::Error;
    ~DimensionError() override;
};

/// Throws an error of the same class as `e` (one of the family above, else
/// Error) whose message is `prefix` followed by e.what(). For adding where
/// an error came from (file, JSON path, plugin) without losing what it is.
[[noreturn]] EBNN_API void rethrow_with_prefix(const Error& e, const std::string& prefix);

}  // namespace ebnn
