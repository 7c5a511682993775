#pragma once
// Activations and their first two derivatives, the derivatives written in
// terms of the activation value a = act(z) (what the passes keep).
#include <Eigen/Core>

#include "network.hpp"
#include "sigmoid.hpp"

namespace ebnn::mlp {

/// z <- act(z), elementwise.
template <class Derived>
void activate(Activation f, Eigen::MatrixBase<Derived>& z) {
    // On direct storage of dynamic size Eigen walks one array (a matrix, a
    // map, leading columns: LinearAccessBit, which Eigen 3.4 puts on the
    // evaluator) or one array per column (a block of rows);
    // sigmoid_in_place on the same arrays gives the bits of Eigen's
    // expression (see sigmoid.hpp). Anything else keeps the expression.
    constexpr bool direct = (Derived::Flags & Eigen::DirectAccessBit) && Derived::InnerStrideAtCompileTime == 1 &&
                            Derived::SizeAtCompileTime == Eigen::Dynamic;
    constexpr bool linear = (Eigen::internal::evaluator<Derived>::Flags & Eigen::LinearAccessBit) != 0;
    switch (f) {
        case Activation::linear: break;
        case Activation::sigmoid:
            if constexpr (direct && linear) {
                sigmoid_in_place(z.derived().data(), static_cast<std::size_t>(z.size()));
            } else if constexpr (direct) {
                for (Eigen::Index j = 0; j < z.outerSize(); ++j)
                    sigmoid_in_place(z.derived().data() + j * z.outerStride(), static_cast<std::size_t>(z.innerSize()));
            } else {
                z.array() = 1.0 / (1.0 + (-z.array()).exp());
            }
            break;
        case Activation::tanh: z.array() = z.array().tanh(); break;
    }
}

/// d1 <- act'(z) from a = act(z), written into existing storage.
template <class DA, class DD>
void derivative_into(Activation f, const Eigen::MatrixBase<DA>& a, Eigen::MatrixBase<DD>& d1) {
    switch (f) {
        case Activation::sigmoid: d1.array() = a.array() * (1.0 - a.array()); break;
        case Activation::tanh: d1.array() = 1.0 - a.array().square(); break;
        case Activation::linear: d1.setOnes(); break;
    }
}

/// g <- act'(z) . g, in place, with act' from a = act(z) (a backward step).
template <class DA, class DG>
void scale_by_derivative(Activation f, const Eigen::MatrixBase<DA>& a, Eigen::MatrixBase<DG>& g) {
    switch (f) {
        case Activation::sigmoid: g.array() *= a.array() * (1.0 - a.array()); break;
        case Activation::tanh: g.array() *= 1.0 - a.array().square(); break;
        case Activation::linear: break;
    }
}

/// dz += act''(z) . R, with act'' from a = act(z) and d1 = act'(z).
template <class DA, class DD, class DR, class DZ>
void add_second_derivative_term(Activation f, const Eigen::MatrixBase<DA>& a,
                                const Eigen::MatrixBase<DD>& d1, const Eigen::MatrixBase<DR>& R,
                                Eigen::MatrixBase<DZ>&& dz) {
    switch (f) {
        case Activation::sigmoid:  // s'' = s' (1 - 2 s)
            dz.array() += d1.array() * (1.0 - 2.0 * a.array()) * R.array();
            break;
        case Activation::tanh:  // t'' = -2 t t'
            dz.array() -= 2.0 * a.array() * d1.array() * R.array();
            break;
        case Activation::linear: break;
    }
}

}  // namespace ebnn::mlp
