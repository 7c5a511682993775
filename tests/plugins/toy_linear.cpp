// y = W x + b fitted by least squares on values (slopes ignored): the
// smallest real approximator, for registry and model-file tests.
#include <Eigen/Dense>
#include <sstream>

#include "ebnn/binary_io.hpp"
#include "ebnn/plugin.hpp"

namespace {

class ToyLinear final : public ebnn::Approximator {
public:
    explicit ToyLinear(const ebnn::ApproximatorSpec& spec)
        : W_(ebnn::Matrix::Zero(spec.output_dim, spec.input_dim)),
          b_(ebnn::Vector::Constant(spec.output_dim, spec.params.value("bias", 0.0))) {}
    ebnn::Index input_dim() const override { return W_.cols(); }
    ebnn::Index output_dim() const override { return W_.rows(); }
    void predict_batch(ebnn::ConstMatrixRef X, ebnn::MatrixRef Y) const override {
        Y = (W_ * X).colwise() + b_;
    }
    void vjp(ebnn::ConstVectorRef, ebnn::ConstVectorRef v, ebnn::VectorRef out) const override {
        out = W_.transpose() * v;
    }
    bool supports_slopes() const override { return false; }
    ebnn::FitReport fit(const ebnn::TrainingSet& data) override {
        data.validate(input_dim(), output_dim());
        ebnn::Matrix A(data.size(), input_dim() + 1);
        A << data.inputs.transpose(), ebnn::Vector::Ones(data.size());
        const ebnn::Matrix sol = A.colPivHouseholderQr().solve(data.targets.transpose());
        W_ = sol.topRows(input_dim()).transpose();
        b_ = sol.bottomRows(1).transpose();
        ebnn::FitReport r;
        r.epochs = 1;
        r.value_loss = (A * sol - data.targets.transpose()).squaredNorm() / static_cast<double>(data.size());
        return r;
    }
    void save(std::ostream& out) const override {
        ebnn::binary::write_matrix(out, W_);
        ebnn::binary::write_matrix(out, b_);
    }
    void load(std::istream& in) override {
        ebnn::Matrix W = ebnn::binary::read_matrix(in), b = ebnn::binary::read_matrix(in);
        ebnn::binary::expect_end(in);
        if (W.rows() != W_.rows() || W.cols() != W_.cols() || b.rows() != b_.rows() || b.cols() != 1)
            throw ebnn::ModelFileError("toy-linear: saved dimensions do not match");
        W_ = std::move(W);
        b_ = b.col(0);
    }

private:
    ebnn::Matrix W_;
    ebnn::Vector b_;
};

std::unique_ptr<ebnn::Approximator> create(const ebnn::ApproximatorSpec& spec) {
    return std::make_unique<ToyLinear>(spec);
}

constexpr const char* kSchema = R"({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "bias": {"type": "number", "default": 0.0, "description": "initial bias"}
  }
})";

}  // namespace

EBNN_APPROXIMATOR_PLUGIN("toy-linear", "1.0", "least-squares linear model (tests only)", kSchema, create)
