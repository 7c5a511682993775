#pragma once
// One exception family, so callers can tell bad input from bugs.
#include <stdexcept>
#include <string>

namespace ebnn {

struct Error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// A config or parameter block is malformed or violates its schema.
struct ConfigError : Error {
    using Error::Error;
};

/// A plugin cannot be found, loaded, or is of the wrong API version or kind.
struct PluginError : Error {
    using Error::Error;
};

/// A model file is truncated, corrupt, or of an unknown format.
struct ModelFileError : Error {
    using Error::Error;
};

/// NaN or infinity in data, a loss, or a prediction.
struct NumericalError : Error {
    using Error::Error;
};

/// Dimensions of two composed pieces do not fit.
struct DimensionError : Error {
    using Error::Error;
};

}  // namespace ebnn
