#pragma once
// The approximator checks, one function each. A check takes exactly the
// fixtures it needs: the shared reference model read-only (const), anything
// it changes built fresh from the factory. Each returns the PASS detail or
// throws (CheckFailed: the FAIL detail).
#include <string>

#include "approximator_fixtures.hpp"

namespace ebnn::conformance {

// Building and fitting.
std::string check_construction(const ModelFactory& factory, const Problem& problem);
std::string check_value_fit(const ReferenceFit& fit, const Problem& problem, const ConformanceOptions& options);
std::string check_fit_determinism(const Approximator& reference, const ModelFactory& factory, const Problem& problem);
std::string check_slope_fit(const Approximator& reference, const ModelFactory& factory, const Problem& problem,
                            const ConformanceOptions& options);

// Derivatives and the routes to the same numbers.
std::string check_jacobian_vs_finite_differences(const Approximator& model, const Problem& problem,
                                                 const ConformanceOptions& options);
std::string check_vjp_vs_jacobian(const Approximator& model, const Problem& problem,
                                  const ConformanceOptions& options);
std::string check_predict_and_vjp_vs_parts(const Approximator& model, const Problem& problem,
                                           const ConformanceOptions& options);
std::string check_predict_batch_vs_predict_one(const Approximator& model, const Problem& problem,
                                               const ConformanceOptions& options);
/// vjp_batch and jacobian_batch against vjp and jacobian: bitwise where the
/// model says its batch is exact, else to the consistency tolerance.
std::string check_batched_derivatives(const Approximator& model, const Problem& problem,
                                      const ConformanceOptions& options);

// The const methods under load (approximator_const_checks.cpp).
std::string check_no_allocation(const Approximator& model, const Problem& problem);
std::string check_thread_safety(const Approximator& model, const Problem& problem, const ConformanceOptions& options);

// Model files and the plugin's save/load (approximator_file_checks.cpp).
std::string check_save_load_round_trip(const Approximator& reference, const ModelFactory& factory,
                                       const ModelFiles& files, const Problem& problem);
std::string check_refit_after_load(const ModelFactory& factory, const ModelFiles& files, const Problem& problem);
std::string check_corrupt_file_refused(const Approximator& reference, const ModelFactory& factory,
                                       const ModelFiles& files);
std::string check_truncated_payload_refused(const Approximator& reference, const ModelFactory& factory,
                                            const Problem& problem);
std::string check_trailing_bytes_refused(const Approximator& reference, const ModelFactory& factory,
                                         const Problem& problem);

// Bad training data.
std::string check_nan_refused(const ModelFactory& factory, const Problem& problem);
std::string check_wrong_size_refused(const ModelFactory& factory, const Problem& problem);

}  // namespace ebnn::conformance
