// The memory of NearestModel: fit() replaces it, save()/load() copy it
// exactly. load() reads and checks everything before touching *this, and
// allocates no more than the payload holds.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "ebnn/binary_io.hpp"
#include "ebnn/error.hpp"
#include "nearest_model.hpp"

namespace ebnn::nearest {
namespace {

constexpr std::uint32_t kMagic = 0x5453524Eu;  // "NRST" little-endian
constexpr std::uint32_t kVersion = 1;

/// How many doubles the rest of `in` can hold: a bound for the next matrix,
/// so that a corrupt size is refused before anything is allocated for it.
Index doubles_left(std::istream& in) {
    const auto here = in.tellg();
    if (here < 0) return Index{1} << 26;  // not seekable: binary::read_matrix's own bound
    in.seekg(0, std::ios::end);
    const auto end = in.tellg();
    in.seekg(here);
    return end <= here ? 0 : static_cast<Index>((end - here) / static_cast<std::streamoff>(sizeof(double)));
}

}  // namespace

void NearestModel::commit(Matrix X, Matrix Y, Matrix S) {
    // Replay refits with the stored inputs plus the new episode's: then the
    // index keeps what it has and only adds the new points.
    const Index old = X_.cols();
    const bool extends = X.rows() == X_.rows() && X.cols() >= old && X.leftCols(old) == X_;
    X_ = std::move(X);
    Y_ = std::move(Y);
    S_ = std::move(S);
    index_->assign(X_, extends ? old : 0);
    cache_->memory_changed(X_.cols(), extends ? old : 0);
}

FitReport NearestModel::fit(const TrainingSet& data) {
    data.validate(d_, m_, "nearest: training set");
    const Index n = data.size();
    Matrix S;
    if (data.has_slopes()) {
        S.resize(m_ * d_, n);
        bool any = false;
        for (Index i = 0; i < n; ++i) {
            const double alpha = data.slope_weights.size() ? data.slope_weights[i] : 0.0;
            const double w = !(alpha > 0.0) ? 0.0 : opt_.slope_use == SlopeUse::full ? 1.0 : std::min(alpha, 1.0);
            S.col(i) = w * data.slopes.col(i);
            any = any || w != 0.0;
        }
        if (!any) S.resize(0, 0);  // all zero: skip the slope term entirely
    }
    commit(data.inputs, data.targets, std::move(S));

    FitReport report;
    report.validation_loss = std::numeric_limits<double>::quiet_NaN();
    if (!opt_.report_loss || n == 0) return report;
    Vector y(m_);
    Matrix J(m_, d_);
    double values = 0.0, slopes = 0.0;
    for (Index i = 0; i < n; ++i) {
        predict_one(data.inputs.col(i), y);
        values += (y - data.targets.col(i)).squaredNorm();
        if (data.has_slopes() && data.slope_weights.size() && data.slope_weights[i] > 0.0) {
            jacobian(data.inputs.col(i), J);
            slopes += data.slope_weights[i] * (J - data.slope(i)).squaredNorm();
        }
    }
    report.value_loss = values / static_cast<double>(n);
    report.slope_loss = slopes / static_cast<double>(n);
    if (!std::isfinite(report.value_loss) || !std::isfinite(report.slope_loss))
        throw NumericalError("nearest: training loss is not finite");
    return report;
}

void NearestModel::save(std::ostream& out) const {
    binary::write<std::uint32_t>(out, kMagic);
    binary::write<std::uint32_t>(out, kVersion);
    binary::write<std::int64_t>(out, d_);
    binary::write<std::int64_t>(out, m_);
    binary::write_matrix(out, X_);
    binary::write_matrix(out, Y_);
    binary::write_matrix(out, S_);
}

void NearestModel::load(std::istream& in) {
    auto fail = [](const std::string& what) -> void { throw ModelFileError("nearest model payload: " + what); };
    if (binary::read<std::uint32_t>(in) != kMagic) fail("not a nearest-neighbour memory (bad magic)");
    if (const auto v = binary::read<std::uint32_t>(in); v != kVersion)
        fail("format version " + std::to_string(v) + ", this plugin reads " + std::to_string(kVersion));
    const auto d = binary::read<std::int64_t>(in), m = binary::read<std::int64_t>(in);
    if (d != d_ || m != m_)
        fail("saved for " + std::to_string(d) + " -> " + std::to_string(m) + ", this model is " +
             std::to_string(d_) + " -> " + std::to_string(m_));
    Matrix X = binary::read_matrix(in, doubles_left(in));
    Matrix Y = binary::read_matrix(in, doubles_left(in));
    Matrix S = binary::read_matrix(in, doubles_left(in));
    binary::expect_end(in);
    const Index n = X.cols();
    if (X.rows() != d_ || Y.rows() != m_ || Y.cols() != n)
        fail("stored inputs/values have inconsistent shapes");
    if (S.size() != 0 && (S.rows() != m_ * d_ || S.cols() != n)) fail("stored slopes have an inconsistent shape");
    if (!X.allFinite() || !Y.allFinite() || !S.allFinite()) fail("NaN or infinity in the stored memory");
    commit(std::move(X), std::move(Y), std::move(S));
}

}  // namespace ebnn::nearest
