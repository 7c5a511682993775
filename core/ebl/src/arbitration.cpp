#include "ebnn/arbitration.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/oracle_arbitration.hpp"

namespace ebnn {

LobStar::LobStar(double delta_max) : delta_max_(delta_max) {
    if (!(delta_max > 0.0) || !std::isfinite(delta_max))
        throw ConfigError(fmt::format("LOB*: delta_max must be a positive number, got {}", delta_max));
}

double LobStar::alpha(double delta) const { return std::max(0.0, 1.0 - delta / delta_max_); }

std::string LobStar::describe() const { return fmt::format("LOB*(delta_max={:g})", delta_max_); }

StaticAlpha::StaticAlpha(double alpha) : alpha_(alpha) {
    if (!(alpha >= 0.0) || !std::isfinite(alpha))
        throw ConfigError(fmt::format("static alpha must be a non-negative number, got {}", alpha));
}

double StaticAlpha::alpha(double) const { return alpha_; }

std::string StaticAlpha::describe() const { return fmt::format("static(alpha={:g})", alpha_); }

double PureInduction::alpha(double) const { return 0.0; }

std::string PureInduction::describe() const { return "induction(alpha=0)"; }

std::unique_ptr<ArbitrationPolicy> make_arbitration(const ArbitrationSettings& settings, const std::string& context) {
    try {
        switch (settings.policy) {
            case ArbitrationSettings::Policy::lob_star: return std::make_unique<LobStar>(settings.delta_max);
            case ArbitrationSettings::Policy::static_alpha: return std::make_unique<StaticAlpha>(settings.alpha);
            case ArbitrationSettings::Policy::induction: return std::make_unique<PureInduction>();
            case ArbitrationSettings::Policy::oracle:
                return std::make_unique<OracleArbitration>(settings.slope_error_max);
        }
    } catch (const ConfigError& e) {
        if (std::string_view(e.what()).starts_with(context)) throw;
        throw ConfigError(context + ": " + e.what());
    }
    throw ConfigError(context + ": unknown arbitration policy");
}

}  // namespace ebnn
