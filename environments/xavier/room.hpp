#pragma once
// Room geometry: walls, circular and box obstacles; ray casting (sonar,
// laser, the avoidance routine) and body-overlap tests (motion).
#include <vector>

namespace ebnn::xavier {

struct Vec2 {
    double x = 0.0, y = 0.0;
};

struct Circle {
    Vec2 center;
    double radius = 0.0;
};

struct Box {
    Vec2 min, max;
};

/// Distance along the unit direction (dx, dy) from p to the disc, 0 if p is
/// inside it, +infinity if the ray misses.
double ray_to_circle(Vec2 p, double dx, double dy, const Circle& c);

class Room {
public:
    Room() = default;
    Room(double width, double height, std::vector<Circle> circles, std::vector<Box> boxes);

    double width() const { return width_; }
    double height() const { return height_; }
    /// Distance from `from` along the unit direction (dx, dy) to the first wall
    /// or obstacle, capped at max_range. `from` must be inside the room.
    double raycast(Vec2 from, double dx, double dy, double max_range) const;
    /// Whether a disc of radius r at p overlaps a wall or an obstacle.
    bool overlaps(Vec2 p, double r) const;

    std::vector<Circle> circles;
    std::vector<Box> boxes;

private:
    double width_ = 0.0, height_ = 0.0;
};

}  // namespace ebnn::xavier
