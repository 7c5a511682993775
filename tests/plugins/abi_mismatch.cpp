// Built with another EIGEN_MAX_ALIGN_BYTES than the host (see
// CMakeLists.txt): the same source API, a different binary layout of every
// Eigen object. Must be refused, naming what differs, before any call.
#include "ebnn/plugin.hpp"

static_assert(EIGEN_MAX_ALIGN_BYTES == 64, "this test plugin must be built with EIGEN_MAX_ALIGN_BYTES=64");

namespace {
std::unique_ptr<ebnn::Approximator> create(const ebnn::ApproximatorSpec&) { return nullptr; }
}  // namespace

EBNN_APPROXIMATOR_PLUGIN("abi-mismatch", "1.0", "built with other Eigen settings (tests only)", "{}", create)
