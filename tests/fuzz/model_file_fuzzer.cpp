// Model files (core/host/include/ebnn/model_file.hpp) and, behind their header,
// the approximator plugins' load(): the file is opened as `ebnn` opens a
// saved model, and a model that loads must then answer a prediction, a VJP
// and a Jacobian (a payload that loads into an inconsistent state shows up
// there, under ASan). Seeds: model files of the mlp and nearest plugins.
//
// The last 8 bytes of a model file are an FNV-1a checksum of the rest, which
// a mutation almost never keeps right; the target re-stamps it, so that the
// mutations reach the header and the payload parsers. (Checksum refusal is
// tested in tests/core/model_file_test.cpp.)
#include <cstring>
#include <string>

#include "ebnn/hash.hpp"
#include "ebnn/model_file.hpp"
#include "ebnn/registry.hpp"
#include "fuzz_support.hpp"

namespace {

/// Bigger models are refused by their plugins or are too slow to probe.
constexpr ebnn::Index kMaxProbedSize = 1 << 16;

void probe(const ebnn::Approximator& model) {
    const ebnn::Index n = model.input_dim(), m = model.output_dim();
    if (n * m > kMaxProbedSize) return;
    const ebnn::Vector x = ebnn::Vector::LinSpaced(n, -1.0, 1.0);
    ebnn::Vector y(m), v = ebnn::Vector::Ones(m), g(n);
    ebnn::Matrix J(m, n);
    model.predict_one(x, y);
    model.vjp(x, v, g);
    model.jacobian(x, J);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string bytes(ebnn::fuzz::as_text(data, size));
    if (bytes.size() >= sizeof(std::uint64_t)) {
        const std::size_t body = bytes.size() - sizeof(std::uint64_t);
        const std::uint64_t checksum = ebnn::fnv1a(std::string_view(bytes).substr(0, body));
        std::memcpy(bytes.data() + body, &checksum, sizeof checksum);
    }
    const auto file = ebnn::fuzz::write_scratch("model.ebnnmodel", bytes);
    ebnn::fuzz::expect_only_ebnn_errors([&] {
        const auto loaded = ebnn::load_model_file(file, ebnn::fuzz::registry());
        probe(*loaded.model);
    });
    return 0;
}
