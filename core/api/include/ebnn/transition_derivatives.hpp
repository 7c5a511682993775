#pragma once
// An optional interface an environment may implement besides Environment:
// the true derivatives of its transitions, in observation space. A host asks
// for it with transition_derivatives_of(env) (a dynamic_cast, so Environment's
// layout and vtable, and so kPluginApiVersion, are unchanged); environments
// that cannot differentiate themselves simply do not implement it.
//
// The observation o may not span its whole space: simworld's 4 values are a
// function of a 3-dimensional pose, so o moves on a 3-dimensional manifold
// and d o'/d o is defined only along it. An implementation therefore reports
//   next_observation  J = (d o'/d state) (d o/d state)^+, the minimum-norm
//                     Jacobian: exact along the directions o can move in,
//                     zero across them;
//   tangent           P = (d o/d state) (d o/d state)^+, the orthogonal
//                     projector onto those directions (the identity when o
//                     determines a state of its own dimension).
// A slope v^T d(...)/d o is comparable with the truth only after P: its part
// across the manifold is never evaluated by anything that sees only o.
//
// The derivatives are taken at the environment's current true state (the one
// behind its last observation), for the step step(action) would make; the
// state is left unchanged.
#include "ebnn/environment.hpp"
#include "ebnn/export.hpp"
#include "ebnn/types.hpp"

namespace ebnn {

struct TransitionDerivatives {
    Matrix next_observation;  ///< n x n: d o_{t+1} / d o_t (see above)
    Vector reward;            ///< n: d r_t / d o_t
    Matrix tangent;           ///< n x n: projector onto the directions o_t can move in
};

class EBNN_API DifferentiableEnvironment {
public:
    virtual ~DifferentiableEnvironment();  // key function in the core (export.hpp)
    /// The derivatives of step(action) from the current state.
    virtual TransitionDerivatives transition_derivatives(int action) const = 0;
};

/// env's true derivatives, or null when it offers none.
EBNN_API const DifferentiableEnvironment* transition_derivatives_of(const Environment& env);

}  // namespace ebnn
