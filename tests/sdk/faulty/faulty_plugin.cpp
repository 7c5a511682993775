// A test plugin for the conformance checker: a correct quadratic model
//   y = A1 x + A2 (x.^2) + b,   J = A1 + 2 A2 diag(x)
// fitted (values and slopes) by linear least squares, with one switchable
// defect per contract clause. Each defect must make its check fail.
#include <atomic>
#include <limits>
#include <memory>
#include <string>
#include <thread>

#include <Eigen/Cholesky>

#include <ebnn/binary_io.hpp>
#include <ebnn/error.hpp>
#include <ebnn/plugin.hpp>
#include <ebnn_plugin_schema.hpp>

namespace {

using namespace ebnn;

class Quadratic final : public Approximator {
public:
    Quadratic(const ApproximatorSpec& spec)
        : d_(spec.input_dim), k_(spec.output_dim), defect_(spec.params.at("defect").get<std::string>()),
          ridge_(spec.params.at("ridge").get<double>()), A1_(Matrix::Zero(k_, d_)), A2_(Matrix::Zero(k_, d_)),
          b_(Vector::Zero(k_)), owner_(std::this_thread::get_id()),
          shared_scratch_(std::make_unique<std::atomic<double>[]>(static_cast<std::size_t>(d_))) {}

    Index input_dim() const override { return d_; }
    Index output_dim() const override { return k_; }

    // The hot paths allocate nothing (products straight into the caller's
    // buffers, no temporaries), as the contract asks.
    void predict_one(ConstVectorRef x, VectorRef y) const override {
        y.noalias() = A1_ * x;
        for (Index j = 0; j < d_; ++j) y += (x[j] * x[j]) * A2_.col(j);
        y += b_;
        if (defect_ == "thread_dependent" && std::this_thread::get_id() != owner_) y.array() += 1e-9;
        if (defect_ == "nan_q" && fitted_) y.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    void predict_batch(ConstMatrixRef X, MatrixRef Y) const override {
        for (Index c = 0; c < X.cols(); ++c) {
            auto y = Y.col(c);
            predict_one(X.col(c), y);
            if (defect_ == "batch") y.array() += 1e-6 * static_cast<double>(c);
            if (defect_ == "batch_stride")  // assumes a contiguous Y
                for (Index r = 0; r < k_; ++r) Y.data()[r + k_ * c] = y[r];
        }
    }
    void jacobian(ConstVectorRef x, MatrixRef J) const override {
        J = A1_;
        for (Index j = 0; j < d_; ++j) J.col(j) += (defect_ == "jacobian" ? -2.0 : 2.0) * x[j] * A2_.col(j);
    }
    void vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const override {
        if (defect_ == "vjp_allocates") {
            const Vector a2v = A2_.transpose() * v;  // a heap temporary per call
            out.noalias() = A1_.transpose() * v;
            out += 2.0 * x.cwiseProduct(a2v);
        } else if (defect_ == "vjp_race") {
            // Scratch shared by every caller, written first and read last: two
            // threads in vjp at once read each other's numbers. (Relaxed
            // atomics: the same lost updates as a plain buffer, without
            // undefined behaviour, so sanitizer builds can run this test.)
            for (Index j = 0; j < d_; ++j)
                shared_scratch_[static_cast<std::size_t>(j)].store(2.0 * x[j] * A2_.col(j).dot(v),
                                                                   std::memory_order_relaxed);
            out.noalias() = A1_.transpose() * v;
            for (Index j = 0; j < d_; ++j)
                out[j] += shared_scratch_[static_cast<std::size_t>(j)].load(std::memory_order_relaxed);
        } else {
            out.noalias() = A2_.transpose() * v;
            out = 2.0 * x.cwiseProduct(out);
            out.noalias() += A1_.transpose() * v;
        }
        if (defect_ == "vjp") out *= 1.01;
        if (defect_ == "thread_dependent" && std::this_thread::get_id() != owner_) out.array() += 1e-9;
    }
    void predict_and_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y, VectorRef out) const override {
        predict_one(x, y);
        vjp(x, v, out);
        if (defect_ == "predict_and_vjp") y.array() += 1e-3;
    }
    void vjp_batch(ConstMatrixRef X, ConstMatrixRef V, MatrixRef Out) const override {
        DifferentiableModel::vjp_batch(X, V, Out);
        if (defect_ == "vjp_batch_inexact") Out *= 1.0 + 1e-15;  // rounding-sized, yet vjp_batch_exact() says bitwise
    }
    void jacobian_batch(ConstMatrixRef X, MatrixRef Out) const override {
        DifferentiableModel::jacobian_batch(X, Out);
        if (defect_ == "jacobian_batch")
            for (Index c = 0; c < Out.cols(); ++c) Out.col(c).array() += 1e-6 * static_cast<double>(c);
    }
    // Claims only rounding: the check must then find the error by its size.
    bool jacobian_batch_exact() const override { return defect_ != "jacobian_batch"; }

    bool supports_slopes() const override { return true; }

    FitReport fit(const TrainingSet& data) override {
        const bool sizes_ok = data.input_dim() == d_ && data.output_dim() == k_ && data.targets.cols() == data.size();
        if (defect_ == "accepts_wrong_size" && !sizes_ok) return {};  // silently ignores the data
        if (defect_ == "accepts_nan" && !sizes_ok) throw DimensionError("sdk-faulty: wrong sizes");
        if (defect_ != "accepts_nan") data.validate(d_, k_, "sdk-faulty");
        if (defect_ == "no_fit") return {};
        const Index n = data.size(), p = 2 * d_ + 1;
        Matrix G = Matrix::Zero(p, p), R = Matrix::Zero(p, k_);
        Vector psi(p);
        for (Index i = 0; i < n; ++i) {
            const auto x = data.inputs.col(i);
            psi << x, x.cwiseAbs2(), 1.0;
            G.noalias() += psi * psi.transpose();
            R.noalias() += psi * data.targets.col(i).transpose();
            const double alpha = data.has_slopes() && defect_ != "slopes_ignored" ? data.slope_weights[i] : 0.0;
            if (alpha == 0.0) continue;
            for (Index j = 0; j < d_; ++j) {  // dy/dx_j = A1(:,j) + 2 x_j A2(:,j)
                G(j, j) += alpha;
                G(j, d_ + j) += 2.0 * alpha * x[j];
                G(d_ + j, j) += 2.0 * alpha * x[j];
                G(d_ + j, d_ + j) += 4.0 * alpha * x[j] * x[j];
                R.row(j) += alpha * data.slope(i).col(j).transpose();
                R.row(d_ + j) += 2.0 * alpha * x[j] * data.slope(i).col(j).transpose();
            }
        }
        G /= static_cast<double>(n);
        R /= static_cast<double>(n);
        // refit_state: the ridge grows with every fit, and the count is not saved.
        const double ridge = defect_ == "refit_state" ? ridge_ * static_cast<double>(1 + 1000 * fits_++) : ridge_;
        G.diagonal().head(2 * d_).array() += ridge;
        const Matrix theta = G.ldlt().solve(R).transpose();  // k x p
        A1_ = theta.leftCols(d_);
        A2_ = theta.middleCols(d_, d_);
        b_ = theta.col(2 * d_);
        if (defect_ == "nondeterministic") b_.array() += 1e-12 * static_cast<double>(++fit_calls_);
        fitted_ = true;
        FitReport report;
        report.epochs = 1;
        return report;
    }

    void save(std::ostream& out) const override {
        if (defect_ == "save_inexact") {
            binary::write_matrix(out, A1_.cast<float>().cast<double>());
        } else {
            binary::write_matrix(out, A1_);
        }
        binary::write_matrix(out, A2_);
        binary::write_matrix(out, b_);
    }
    void load(std::istream& in) override {
        if (defect_ == "load_not_strong") {  // assigns as it reads
            A1_ = binary::read_matrix(in);
            A2_ = binary::read_matrix(in);
            b_ = binary::read_matrix(in);
            binary::expect_end(in);
            return;
        }
        Matrix a1 = binary::read_matrix(in), a2 = binary::read_matrix(in), b = binary::read_matrix(in);
        if (defect_ != "load_trailing") binary::expect_end(in);
        if (a1.rows() != k_ || a1.cols() != d_ || a2.rows() != k_ || a2.cols() != d_ || b.rows() != k_ ||
            b.cols() != 1)
            throw ModelFileError("sdk-faulty: payload shapes do not fit");
        A1_ = std::move(a1);
        A2_ = std::move(a2);
        b_ = b.col(0);
    }

private:
    Index d_, k_;
    std::string defect_;
    double ridge_;
    Matrix A1_, A2_;
    Vector b_;
    std::thread::id owner_;
    bool fitted_ = false;
    int fits_ = 0;
    std::unique_ptr<std::atomic<double>[]> shared_scratch_;
    static inline std::atomic<int> fit_calls_{0};
};

std::unique_ptr<Approximator> make(const ApproximatorSpec& spec) { return std::make_unique<Quadratic>(spec); }

}  // namespace

EBNN_APPROXIMATOR_PLUGIN(SDK_TEST_PLUGIN_NAME, "1.0", "conformance-checker test model with switchable defects",
                         ebnn_plugin_schema::text, make)
