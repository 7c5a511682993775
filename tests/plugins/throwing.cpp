// An approximator that throws on request, from its factory or from fit():
// what a plugin author who follows the guide (throw ebnn errors) or who does
// not (std::runtime_error, an int) makes the host see.
#include <stdexcept>
#include <string>

#include "ebnn/error.hpp"
#include "ebnn/plugin.hpp"

namespace {

class Throwing final : public ebnn::Approximator {
public:
    explicit Throwing(const ebnn::ApproximatorSpec& spec)
        : in_(spec.input_dim), out_(spec.output_dim), fit_throws_(spec.params.value("fit_throws", false)) {}
    ebnn::Index input_dim() const override { return in_; }
    ebnn::Index output_dim() const override { return out_; }
    void predict_batch(ebnn::ConstMatrixRef, ebnn::MatrixRef Y) const override {
        Y.setZero();
    }
    void vjp(ebnn::ConstVectorRef, ebnn::ConstVectorRef, ebnn::VectorRef out) const override { out.setZero(); }
    bool supports_slopes() const override { return false; }
    ebnn::FitReport fit(const ebnn::TrainingSet&) override {
        if (fit_throws_) throw ebnn::NumericalError("throwing: loss became NaN in epoch 3");
        return {};
    }
    void save(std::ostream&) const override {}
    void load(std::istream&) override {}

private:
    ebnn::Index in_, out_;
    bool fit_throws_;
};

std::unique_ptr<ebnn::Approximator> create(const ebnn::ApproximatorSpec& spec) {
    const auto what = spec.params.value("factory_throws", std::string("nothing"));
    if (what == "config_error") throw ebnn::ConfigError("/size: must be at most 3, got 7");
    if (what == "runtime_error") throw std::runtime_error("cannot open /dev/gpu0");
    if (what == "int") throw 42;
    return std::make_unique<Throwing>(spec);
}

constexpr const char* kSchema = R"({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "factory_throws": {"enum": ["nothing", "config_error", "runtime_error", "int"], "default": "nothing"},
    "fit_throws": {"type": "boolean", "default": false}
  }
})";

}  // namespace

EBNN_APPROXIMATOR_PLUGIN("throwing", "1.0", "throws on request (tests only)", kSchema, create)
