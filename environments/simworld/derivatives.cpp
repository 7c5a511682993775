// simworld's true transition derivatives (ebnn/transition_derivatives.hpp).
//
// The state is the pose s = (x, y, heading); the observation o = O(s) has
// 4 values, so it moves on a 3-dimensional manifold of R^4. With
// B = dO/ds at s, S = ds'/ds for the step and B' = dO/ds at s':
//   d o'/d o = B' S B^+   (B^+ the pseudo-inverse: exact along the manifold,
//                          zero across it),
//   tangent  = B B^+,
//   d r/d o  = 0          (the pay-off is piecewise constant in the pose: it
//                          changes only where a perturbation changes the
//                          event, where it has no derivative).
// O is differentiated analytically (distance and atan2 bearing per centre;
// the wrap of a bearing at +-pi is a jump and is ignored). S is analytic
// for a free step, s' = (x + l cos h', y + l sin h', h'), h' = h + turn;
// for a step that ends on contact (goal or collision, where the robot stops
// at the first touch) S is a central difference of move() in the pose. The
// contact step is the last of its episode, so its d o'/d o enters no slope
// (Eq. 7 uses the pay-off there).
#include <cmath>
#include <numbers>

#include <Eigen/QR>

#include "simworld.hpp"

namespace ebnn::simworld {

namespace {

using Matrix43 = Eigen::Matrix<double, 4, 3>;
using Matrix3 = Eigen::Matrix3d;

constexpr double kPoseStep = 1e-6;  // central differences of a contact step

/// dO/ds (4 x 3) at `pose`: rows as in observe(), columns x, y, heading.
Matrix43 observation_jacobian(const Params& p, const Pose& pose) {
    Matrix43 B = Matrix43::Zero();
    auto sense = [&](Vec2 c, int row) {
        const double dx = c.x - pose.x, dy = c.y - pose.y;
        const double rho2 = dx * dx + dy * dy;
        if (rho2 == 0.0) return;  // observe() reports 0, 0 there
        const double rho = std::sqrt(rho2);
        B(row, 0) = -dx / (rho * p.distance_scale);
        B(row, 1) = -dy / (rho * p.distance_scale);
        B(row + 1, 0) = dy / (rho2 * std::numbers::pi);
        B(row + 1, 1) = -dx / (rho2 * std::numbers::pi);
        B(row + 1, 2) = -1.0 / std::numbers::pi;
    };
    sense(p.goal_center, 0);
    sense(p.obstacle_center, 2);
    return B;
}

/// Unwrapped difference of two headings (a - b), for central differences.
double heading_difference(double a, double b) { return wrap_angle(a - b); }

}  // namespace

TransitionDerivatives SimWorld::transition_derivatives(int action) const {
    check_action(action);
    const Move m = move(pose_, action);
    Matrix3 S;
    if (m.event == nullptr) {
        const double l = params_.step_length;
        S << 1.0, 0.0, -l * std::sin(m.pose.heading),  //
            0.0, 1.0, l * std::cos(m.pose.heading),    //
            0.0, 0.0, 1.0;
    } else {
        for (int k = 0; k < 3; ++k) {
            Pose plus = pose_, minus = pose_;
            double* const up = k == 0 ? &plus.x : k == 1 ? &plus.y : &plus.heading;
            double* const down = k == 0 ? &minus.x : k == 1 ? &minus.y : &minus.heading;
            *up += kPoseStep;
            *down -= kPoseStep;
            const Pose a = move(plus, action).pose, b = move(minus, action).pose;
            S.col(k) << (a.x - b.x) / (2 * kPoseStep), (a.y - b.y) / (2 * kPoseStep),
                heading_difference(a.heading, b.heading) / (2 * kPoseStep);
        }
    }
    const Matrix43 B = observation_jacobian(params_, pose_);
    const Eigen::Matrix<double, 3, 4> B_plus = B.completeOrthogonalDecomposition().pseudoInverse();
    TransitionDerivatives d;
    d.next_observation = observation_jacobian(params_, m.pose) * S * B_plus;
    d.reward = Vector::Zero(4);
    d.tangent = B * B_plus;
    return d;
}

}  // namespace ebnn::simworld
