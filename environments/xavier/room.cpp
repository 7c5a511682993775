#include "room.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ebnn::xavier {

double ray_to_circle(Vec2 p, double dx, double dy, const Circle& c) {
    const double fx = p.x - c.center.x, fy = p.y - c.center.y;
    const double b = fx * dx + fy * dy, c0 = fx * fx + fy * fy - c.radius * c.radius;
    if (c0 <= 0) return 0.0;
    const double disc = b * b - c0;
    if (disc < 0 || b >= 0) return std::numeric_limits<double>::infinity();
    return c0 / (-b + std::sqrt(disc));  // the entry root, free of cancellation
}

Room::Room(double width, double height, std::vector<Circle> c, std::vector<Box> b)
    : circles(std::move(c)), boxes(std::move(b)), width_(width), height_(height) {}

double Room::raycast(Vec2 p, double dx, double dy, double max_range) const {
    double t = max_range;
    // Walls, seen from inside.
    if (dx > 0) t = std::min(t, (width_ - p.x) / dx);
    if (dx < 0) t = std::min(t, -p.x / dx);
    if (dy > 0) t = std::min(t, (height_ - p.y) / dy);
    if (dy < 0) t = std::min(t, -p.y / dy);
    for (const auto& c : circles) t = std::min(t, ray_to_circle(p, dx, dy, c));
    for (const auto& box : boxes) {  // slab method
        double lo = 0.0, hi = std::numeric_limits<double>::infinity();
        const double o[2] = {p.x, p.y}, d[2] = {dx, dy}, mn[2] = {box.min.x, box.min.y}, mx[2] = {box.max.x, box.max.y};
        bool miss = false;
        for (int k = 0; k < 2 && !miss; ++k) {
            if (d[k] == 0.0) {
                miss = o[k] < mn[k] || o[k] > mx[k];
                continue;
            }
            double t0 = (mn[k] - o[k]) / d[k], t1 = (mx[k] - o[k]) / d[k];
            if (t0 > t1) std::swap(t0, t1);
            lo = std::max(lo, t0);
            hi = std::min(hi, t1);
            miss = lo > hi;
        }
        if (!miss) t = std::min(t, lo);
    }
    return std::max(t, 0.0);
}

bool Room::overlaps(Vec2 p, double r) const {
    if (p.x < r || p.x > width_ - r || p.y < r || p.y > height_ - r) return true;
    for (const auto& c : circles) {
        const double reach = c.radius + r;
        if ((p.x - c.center.x) * (p.x - c.center.x) + (p.y - c.center.y) * (p.y - c.center.y) < reach * reach)
            return true;
    }
    for (const auto& b : boxes) {
        const double cx = std::clamp(p.x, b.min.x, b.max.x), cy = std::clamp(p.y, b.min.y, b.max.y);
        if ((p.x - cx) * (p.x - cx) + (p.y - cy) * (p.y - cy) < r * r) return true;
    }
    return false;
}

}  // namespace ebnn::xavier
