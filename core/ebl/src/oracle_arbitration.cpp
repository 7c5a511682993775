#include "ebnn/oracle_arbitration.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ebnn/error.hpp"

namespace ebnn {

OracleArbitration::OracleArbitration(double slope_error_max) : slope_error_max_(slope_error_max) {
    if (!(slope_error_max > 0.0) || !std::isfinite(slope_error_max))
        throw ConfigError(fmt::format("oracle: slope_error_max must be a positive number, got {}", slope_error_max));
}

double OracleArbitration::alpha(double) const {
    throw Error("the oracle arbitration needs each example's true slope error, which only an environment "
                "with true transition derivatives gives");
}

double OracleArbitration::alpha_given_slope_error(double, double true_slope_error) const {
    return std::max(0.0, 1.0 - true_slope_error / slope_error_max_);
}

std::string OracleArbitration::describe() const {
    return fmt::format("oracle(slope_error_max={:g})", slope_error_max_);
}

}  // namespace ebnn
