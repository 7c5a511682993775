#include "ebnn/finite_difference.hpp"

#include <algorithm>
#include <cmath>

namespace ebnn {

Matrix numerical_jacobian(const DifferentiableModel& model, ConstVectorRef x, double h) {
    Matrix J(model.output_dim(), model.input_dim());
    Vector xp = x, yp(model.output_dim()), ym(model.output_dim());
    for (Index j = 0; j < model.input_dim(); ++j) {
        xp[j] = x[j] + h;
        model.predict_one(xp, yp);
        xp[j] = x[j] - h;
        model.predict_one(xp, ym);
        xp[j] = x[j];
        J.col(j) = (yp - ym) / (2.0 * h);
    }
    return J;
}

Vector numerical_gradient(const std::function<double(ConstVectorRef)>& f, ConstVectorRef x,
                          double h) {
    Vector g(x.size());
    Vector xp = x;
    for (Index j = 0; j < x.size(); ++j) {
        xp[j] = x[j] + h;
        const double fp = f(xp);
        xp[j] = x[j] - h;
        const double fm = f(xp);
        xp[j] = x[j];
        g[j] = (fp - fm) / (2.0 * h);
    }
    return g;
}

double relative_error(const Matrix& a, const Matrix& b) {
    double worst = 0.0;
    for (Index i = 0; i < a.size(); ++i)
        worst = std::max(worst, std::abs(a.data()[i] - b.data()[i]) / std::max(1.0, std::abs(b.data()[i])));
    return worst;
}

}  // namespace ebnn
