#include "mlp_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <limits>
#include <new>
#include <numeric>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "ebnn/binary_io.hpp"
#include "ebnn/error.hpp"

namespace ebnn::mlp {
namespace {

constexpr char kMagic[8] = {'E', 'B', 'N', 'N', '-', 'M', 'L', 'P'};
// 2: adds the "fitted" flag; 3: adds the random streams of later fits (a
// loaded model refits exactly like the original). Version 2 is still read.
constexpr std::uint32_t kPayloadVersion = 3;
constexpr std::uint32_t kOldestPayloadVersion = 2;

std::string describe(const std::vector<Index>& sizes) {
    std::string s;
    for (std::size_t i = 0; i < sizes.size(); ++i) {
        if (i > 0) s += '-';
        s += std::to_string(sizes[i]);
    }
    return s;
}

Network make_network(const ApproximatorSpec& spec, const MlpOptions& o) {
    std::vector<Index> sizes{spec.input_dim};
    sizes.insert(sizes.end(), o.hidden.begin(), o.hidden.end());
    sizes.push_back(spec.output_dim);
    Network net(std::move(sizes), o.hidden_activation, o.output_activation);
    Rng rng(derive_seed(spec.seed, "init"));
    net.initialize(rng, o.init_scale);
    return net;
}

/// A rows x cols matrix over `buffer`, growing it when too small (never shrinking).
Eigen::Map<Matrix> grow(std::vector<double>& buffer, Index rows, Index cols) {
    const auto size = static_cast<std::size_t>(rows * cols);
    if (buffer.size() < size) buffer.resize(size);
    return {buffer.data(), rows, cols};
}

}  // namespace

MlpOptions MlpOptions::from_json(const nlohmann::json& p) {
    MlpOptions o;
    try {
        o.hidden = p.at("hidden").get<std::vector<Index>>();
        o.hidden_activation = parse_activation(p.at("hidden_activation").get<std::string>());
        o.output_activation = parse_activation(p.at("output_activation").get<std::string>());
        o.init_scale = p.at("init_scale").get<double>();
        const auto kind = p.at("optimizer").get<std::string>();
        if (kind != "adam" && kind != "sgd") throw ConfigError("optimizer must be 'adam' or 'sgd'");
        auto& opt = o.training.optimizer;
        opt.kind = kind == "sgd" ? OptimizerOptions::Kind::sgd : OptimizerOptions::Kind::adam;
        opt.learning_rate = p.at("learning_rate").get<double>();
        opt.momentum = p.at("momentum").get<double>();
        opt.beta1 = p.at("adam_beta1").get<double>();
        opt.beta2 = p.at("adam_beta2").get<double>();
        opt.epsilon = p.at("adam_epsilon").get<double>();
        o.training.batch_size = p.at("batch_size").get<Index>();
        o.training.epochs = p.at("epochs").get<int>();
        o.training.patience = p.at("patience").get<int>();
        o.validation_fraction = p.at("validation_fraction").get<double>();
        o.min_examples_for_validation = p.at("min_examples_for_validation").get<Index>();
        o.scale_inputs = p.at("scale_inputs").get<bool>();
        o.scale_outputs = p.at("scale_outputs").get<bool>();
        o.warm_start = p.at("warm_start").get<bool>();
    } catch (const nlohmann::json::exception& e) {
        throw ConfigError(std::string("mlp parameters (expected the schema-resolved block): ") + e.what());
    }
    for (Index h : o.hidden)
        if (h <= 0) throw ConfigError("mlp parameters: hidden layer sizes must be positive");
    if (o.training.batch_size <= 0 || o.training.epochs <= 0 || o.training.patience <= 0 ||
        !(o.init_scale > 0) || !(o.training.optimizer.learning_rate > 0))
        throw ConfigError("mlp parameters: batch_size, epochs, patience, init_scale and "
                          "learning_rate must be positive");
    return o;
}

MlpApproximator::MlpApproximator(const ApproximatorSpec& spec)
    : options_(MlpOptions::from_json(spec.params)),
      net_(make_network(spec, options_)),
      initial_(net_),
      scaler_(Scaler::identity(spec.input_dim, spec.output_dim)),
      folded_(net_),
      split_rng_(derive_seed(spec.seed, "split")),
      shuffle_rng_(derive_seed(spec.seed, "shuffle")) {}

namespace {

// The batched methods work in chunks of columns: a pass's values stay
// cache-resident, and a huge batch leaves no huge scratch buffer behind.
constexpr Index kBatchChunk = 256;

/// Columns c .. c + n - 1 of M.
batch::In in_view(ConstMatrixRef M, Index c, Index n) {
    return {M.data() + c * M.outerStride(), M.rows(), n, M.outerStride()};
}
batch::Out out_view(MatrixRef M, Index c, Index n) {
    return {M.data() + c * M.outerStride(), M.rows(), n, M.outerStride()};
}

}  // namespace

void MlpApproximator::predict_batch(ConstMatrixRef X, MatrixRef Y) const {
    if (X.rows() != input_dim() || Y.rows() != output_dim() || Y.cols() != X.cols())
        throw DimensionError("mlp: predict_batch expects " + std::to_string(input_dim()) +
                             " x n inputs and " + std::to_string(output_dim()) + " x n outputs");
    double* scratch = thread_scratch(folded_.forward_scratch(std::min(kBatchChunk, X.cols())));
    for (Index c = 0; c < X.cols(); c += kBatchChunk) {
        const Index n = std::min(kBatchChunk, X.cols() - c);
        folded_.forward(X.middleCols(c, n), Y.middleCols(c, n), scratch);
    }
}

void MlpApproximator::predict_one(ConstVectorRef x, VectorRef y) const {
    predict_batch(x, y);
}

void MlpApproximator::vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const {
    Eigen::Map<Vector> no_value(nullptr, 0);
    predict_and_vjp(x, v, no_value, out);
}

void MlpApproximator::predict_and_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y,
                                      VectorRef out) const {
    if (x.size() != input_dim() || v.size() != output_dim() || out.size() != input_dim())
        throw DimensionError("mlp: vjp expects x and out of size " + std::to_string(input_dim()) +
                             " and v of size " + std::to_string(output_dim()));
    folded_.forward_vjp(x, v, y, out, thread_scratch(folded_.vjp_scratch()));
}

void MlpApproximator::vjp_batch(ConstMatrixRef X, ConstMatrixRef V, MatrixRef Out) const {
    if (X.rows() != input_dim() || V.rows() != output_dim() || Out.rows() != input_dim() ||
        V.cols() != X.cols() || Out.cols() != X.cols())
        throw DimensionError("mlp: vjp_batch expects " + std::to_string(input_dim()) + " x n inputs and outputs and " +
                             std::to_string(output_dim()) + " x n cotangents");
    const batch::Net net = folded_.batch_net();
    double* scratch = thread_scratch(batch::scratch_doubles(net, std::min(kBatchChunk, X.cols())));
    for (Index c = 0; c < X.cols(); c += kBatchChunk) {
        const Index n = std::min(kBatchChunk, X.cols() - c);
        batch::vjp(net, in_view(X, c, n), in_view(V, c, n), out_view(Out, c, n), scratch);
    }
}

void MlpApproximator::jacobian_batch(ConstMatrixRef X, MatrixRef Out) const {
    if (X.rows() != input_dim() || Out.rows() != output_dim() * input_dim() || Out.cols() != X.cols())
        throw DimensionError("mlp: jacobian_batch expects " + std::to_string(input_dim()) + " x n inputs and " +
                             std::to_string(output_dim() * input_dim()) + " x n outputs");
    const batch::Net net = folded_.batch_net();
    double* scratch = thread_scratch(batch::scratch_doubles(net, std::min(kBatchChunk, X.cols())));
    for (Index c = 0; c < X.cols(); c += kBatchChunk) {
        const Index n = std::min(kBatchChunk, X.cols() - c);
        batch::jacobian(net, in_view(X, c, n), out_view(Out, c, n), scratch);
    }
}

void MlpApproximator::jacobian(ConstVectorRef x, MatrixRef J) const {
    if (x.size() != input_dim() || J.rows() != output_dim() || J.cols() != input_dim())
        throw DimensionError("mlp: jacobian expects x of size " + std::to_string(input_dim()) +
                             " and a " + std::to_string(output_dim()) + " x " +
                             std::to_string(input_dim()) + " J");
    folded_.jacobian(x, J, thread_scratch(folded_.jacobian_scratch()));
}

FitReport MlpApproximator::fit(const TrainingSet& data) {
    const Index in = input_dim(), out = output_dim();
    data.validate(in, out, "mlp fit");
    const Index n = data.size();
    if (n == 0) {
        FitReport empty;
        empty.validation_loss = std::numeric_limits<double>::quiet_NaN();
        return empty;
    }

    // The held-out split (fresh each fit, from the 'split' stream).
    std::vector<Index>& order = order_;
    order.resize(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), Index{0});
    Index n_val = 0;
    if (options_.validation_fraction > 0 && n >= options_.min_examples_for_validation) {
        n_val = std::clamp<Index>(
            static_cast<Index>(std::llround(options_.validation_fraction * static_cast<double>(n))), 1,
            n - 1);
        split_rng_.shuffle(order.begin(), order.end());
    }
    validation_.assign(order.begin(), order.begin() + n_val);
    training_.assign(order.begin() + n_val, order.end());
    const std::vector<Index>& validation = validation_;
    const std::vector<Index>& training = training_;

    // Scaling from the training examples only.
    const bool scale_y = options_.scale_outputs && options_.output_activation == Activation::linear;
    Scaler scaler = Scaler::identity(in, out);
    if (options_.scale_inputs || scale_y) {
        if (n_val == 0) {  // training = all examples, in order
            scaler = Scaler::fit(data.inputs, data.targets, options_.scale_inputs, scale_y);
        } else {
            const auto m = static_cast<Index>(training.size());
            auto Xt = grow(subset_x_, in, m);
            auto Yt = grow(subset_y_, out, m);
            for (Index k = 0; k < m; ++k) {
                Xt.col(k) = data.inputs.col(training[static_cast<std::size_t>(k)]);
                Yt.col(k) = data.targets.col(training[static_cast<std::size_t>(k)]);
            }
            scaler = Scaler::fit(Xt, Yt, options_.scale_inputs, scale_y);
        }
    }

    // The data in standardised units: the caller's matrices where a part is
    // not scaled, otherwise scaled copies in reused buffers.
    const bool slopes = data.has_slopes() && (data.slope_weights.array() > 0).any();
    using CMap = Eigen::Map<const Matrix>;
    const bool x_raw = (scaler.x_mean.array() == 0).all() && (scaler.x_scale.array() == 1).all();
    const bool y_raw = (scaler.y_mean.array() == 0).all() && (scaler.y_scale.array() == 1).all();
    const CMap X_raw(data.inputs.data(), in, n), Y_raw(data.targets.data(), out, n);
    const CMap S_raw(data.slopes.data(), in * out, slopes ? n : 0);
    const Eigen::Map<const Vector> alpha(data.slope_weights.data(), slopes ? n : 0);
    CMap X_s = X_raw, Y_s = Y_raw, S_s = S_raw;
    if (!x_raw) {
        auto X = grow(scaled_x_, in, n);
        X = ((data.inputs.colwise() - scaler.x_mean).array().colwise() / scaler.x_scale.array()).matrix();
        new (&X_s) CMap(X.data(), in, n);
    }
    if (!y_raw) {
        auto Y = grow(scaled_y_, out, n);
        Y = ((data.targets.colwise() - scaler.y_mean).array().colwise() / scaler.y_scale.array()).matrix();
        new (&Y_s) CMap(Y.data(), out, n);
    }
    if (slopes && !((scaler.x_scale.array() == 1).all() && (scaler.y_scale.array() == 1).all())) {
        // S~ = diag(1/sy) S diag(sx), element (k, j) at k + j * out.
        Vector w(out * in);
        for (Index j = 0; j < in; ++j)
            for (Index k = 0; k < out; ++k) w[k + j * out] = scaler.x_scale[j] / scaler.y_scale[k];
        auto S = grow(scaled_s_, in * out, n);
        S = (data.slopes.array().colwise() * w.array()).matrix();
        new (&S_s) CMap(S.data(), in * out, n);
    }
    const DataView d{X_s, Y_s, S_s, alpha};

    // Train a copy: a NumericalError leaves the model as it was.
    // Initial weights are meant for standardised data as they are; learned
    // ones are re-expressed so that the warm start keeps their function.
    Network candidate = !options_.warm_start ? initial_
                        : fitted_            ? rescale(net_, scaler_, scaler)
                                             : net_;
    // The final losses are evaluated once, below, in the caller's units.
    const FitReport report = train(candidate, d, training, validation, options_.training, shuffle_rng_,
                                   scratch_, FinalLosses::skip);
    Network folded = rescale(candidate, scaler, Scaler::identity(in, out));
    FitReport result = report;
    {
        // Report in the caller's units (comparable across plugins): the folded
        // network on the unscaled examples. Early stopping used the standardised loss.
        const DataView raw{X_raw, Y_raw, S_raw, alpha};
        const Losses t = mean_losses(folded, raw, training, scratch_);
        result.value_loss = t.value;
        result.slope_loss = t.slope;
        if (!validation.empty()) {
            const Losses v = mean_losses(folded, raw, validation, scratch_);
            result.validation_loss = v.value + v.slope;
        }
        if (!std::isfinite(result.value_loss + result.slope_loss) ||
            std::isinf(result.validation_loss))
            throw NumericalError("mlp fit: the final loss in the data's units is not finite");
    }
    net_ = std::move(candidate);
    scaler_ = scaler;
    folded_ = std::move(folded);
    fitted_ = true;
    return result;
}

namespace {

// The streams the next fit draws from (validation split, shuffles): without
// them a loaded model's next fit would differ from the original's.
void write_streams(std::ostream& out, const Rng& split, const Rng& shuffle) {
    for (const Rng* rng : {&split, &shuffle})
        for (const std::uint64_t word : rng->state()) binary::write<std::uint64_t>(out, word);
}

}  // namespace

void MlpApproximator::save(std::ostream& out) const {
    out.write(kMagic, sizeof kMagic);
    binary::write<std::uint32_t>(out, kPayloadVersion);
    binary::write<std::uint32_t>(out, static_cast<std::uint32_t>(net_.sizes().size()));
    for (Index s : net_.sizes()) binary::write<std::int64_t>(out, s);
    binary::write<std::uint8_t>(out, static_cast<std::uint8_t>(net_.hidden_activation()));
    binary::write<std::uint8_t>(out, static_cast<std::uint8_t>(net_.output_activation()));
    binary::write<std::uint8_t>(out, fitted_ ? 1 : 0);
    binary::write_matrix(out, scaler_.x_mean);
    binary::write_matrix(out, scaler_.x_scale);
    binary::write_matrix(out, scaler_.y_mean);
    binary::write_matrix(out, scaler_.y_scale);
    for (int l = 0; l < net_.num_layers(); ++l) {
        binary::write_matrix(out, net_.weight(l));
        binary::write_matrix(out, net_.bias(l));
    }
    write_streams(out, split_rng_, shuffle_rng_);
}

namespace {

[[noreturn]] void refuse(const std::string& what) {
    throw ModelFileError("mlp model payload: " + what);
}

// Each matrix is read with its expected size as the bound, so a corrupt size
// is refused before it is allocated.
Rng read_stream(std::istream& in, const char* what) {
    Rng::State state;
    for (auto& word : state) word = binary::read<std::uint64_t>(in);
    if (state == Rng::State{}) refuse(std::string("the ") + what + " stream has the all-zero state");
    return Rng::from_state(state);
}

Vector read_vector(std::istream& in, Index size, const char* what, bool positive) {
    const Matrix m = binary::read_matrix(in, size);
    if (m.rows() != size || m.cols() != 1)
        refuse(std::string(what) + " has shape " + std::to_string(m.rows()) + " x " +
               std::to_string(m.cols()) + ", expected " + std::to_string(size) + " x 1");
    if (!m.allFinite() || (positive && !(m.array() > 0).all()))
        refuse(std::string(what) + " holds invalid numbers");
    return m.col(0);
}

}  // namespace

void MlpApproximator::load(std::istream& in) {
    char magic[sizeof kMagic];
    if (!in.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof kMagic) != 0)
        refuse("not an mlp model (bad magic)");
    const auto version = binary::read<std::uint32_t>(in);
    if (version < kOldestPayloadVersion || version > kPayloadVersion)
        refuse("version " + std::to_string(version) + ", this plugin reads versions " +
               std::to_string(kOldestPayloadVersion) + " to " + std::to_string(kPayloadVersion));
    const auto count = binary::read<std::uint32_t>(in);
    if (count != net_.sizes().size())
        refuse(std::to_string(count) + " layers of units, this model has " +
               std::to_string(net_.sizes().size()));
    std::vector<Index> sizes(count);
    for (auto& s : sizes) s = binary::read<std::int64_t>(in);
    if (sizes != net_.sizes())
        refuse("layer sizes " + describe(sizes) + " do not match this model's " + describe(net_.sizes()));
    const auto hidden = binary::read<std::uint8_t>(in);
    const auto output = binary::read<std::uint8_t>(in);
    if (hidden != static_cast<std::uint8_t>(net_.hidden_activation()) ||
        output != static_cast<std::uint8_t>(net_.output_activation()))
        refuse("activations (codes " + std::to_string(hidden) + ", " + std::to_string(output) +
               ") do not match this model's " + to_string(net_.hidden_activation()) + " / " +
               to_string(net_.output_activation()));

    const auto fitted = binary::read<std::uint8_t>(in);
    if (fitted > 1) refuse("bad 'fitted' flag " + std::to_string(fitted));

    Scaler scaler;
    scaler.x_mean = read_vector(in, input_dim(), "input mean", false);
    scaler.x_scale = read_vector(in, input_dim(), "input scale", true);
    scaler.y_mean = read_vector(in, output_dim(), "output mean", false);
    scaler.y_scale = read_vector(in, output_dim(), "output scale", true);
    if (net_.output_activation() != Activation::linear &&
        !((scaler.y_mean.array() == 0).all() && (scaler.y_scale.array() == 1).all()))
        refuse("output scaling with a non-linear output layer");
    Network net = net_;
    for (int l = 0; l < net.num_layers(); ++l) {
        const Matrix W = binary::read_matrix(in, net.weight(l).size());
        const Matrix b = binary::read_matrix(in, net.bias(l).size());
        if (W.rows() != net.weight(l).rows() || W.cols() != net.weight(l).cols() ||
            b.rows() != net.bias(l).size() || b.cols() != 1)
            refuse("weights of layer " + std::to_string(l + 1) + " have the wrong shape");
        if (!W.allFinite() || !b.allFinite())
            refuse("weights of layer " + std::to_string(l + 1) + " hold NaN or infinity");
        net.weight(l) = W;
        net.bias(l) = b.col(0);
    }
    // Version 2 has no streams: the next fit draws from this object's own.
    Rng split = split_rng_, shuffle = shuffle_rng_;
    if (version >= 3) {
        split = read_stream(in, "split");
        shuffle = read_stream(in, "shuffle");
    }
    binary::expect_end(in);
    Network folded = rescale(net, scaler, Scaler::identity(input_dim(), output_dim()));
    // Nothing below throws: the swap is the only change to *this.
    net_ = std::move(net);
    scaler_ = std::move(scaler);
    folded_ = std::move(folded);
    fitted_ = fitted == 1;
    split_rng_ = split;
    shuffle_rng_ = shuffle;
}

}  // namespace ebnn::mlp
