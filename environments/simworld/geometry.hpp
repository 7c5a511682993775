#pragma once
// Swept-circle tests for a straight step p -> p + d (t in [0, 1]): the first
// parameter t at which a moving point enters a disc or leaves a box. Testing
// along the segment (not only at its end) means a step can never tunnel
// through the obstacle or the goal.
#include <cmath>
#include <limits>

namespace ebnn::simworld {

struct Vec2 {
    double x = 0.0, y = 0.0;
};

inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

/// Smallest t in [0, 1] with |p + t d - c| <= r, or kNoHit.
inline double first_disc_hit(Vec2 p, Vec2 d, Vec2 c, double r) {
    const double fx = p.x - c.x, fy = p.y - c.y;
    const double c0 = fx * fx + fy * fy - r * r;
    if (c0 <= 0.0) return 0.0;  // already inside
    const double a = d.x * d.x + d.y * d.y;
    if (a == 0.0) return kNoHit;
    const double b = fx * d.x + fy * d.y;  // half the linear coefficient
    const double disc = b * b - a * c0;
    if (disc < 0.0 || b >= 0.0) return kNoHit;  // misses, or moving away
    // Entry root, written to avoid cancellation: t = c0 / (-b + sqrt(disc)).
    const double t = c0 / (-b + std::sqrt(disc));
    return t <= 1.0 ? t : kNoHit;
}

/// Smallest t in [0, 1] at which p + t d leaves [lo, hi] in one coordinate
/// (lo <= hi), or kNoHit. Already outside gives 0.
inline double first_exit_1d(double p, double d, double lo, double hi) {
    if (p < lo || p > hi) return 0.0;
    if (d > 0.0 && p + d > hi) return (hi - p) / d;
    if (d < 0.0 && p + d < lo) return (lo - p) / d;
    return kNoHit;
}

/// Wrap an angle to (-pi, pi].
inline double wrap_angle(double a) {
    constexpr double pi = 3.14159265358979323846;
    a = std::remainder(a, 2.0 * pi);  // in [-pi, pi]
    return a <= -pi ? a + 2.0 * pi : a;
}

}  // namespace ebnn::simworld
