// Experiment configs as `ebnn run` and `ebnn run --check` read them: the
// file is read, parsed, validated against the experiment schema and every
// plugin's schema, and every plugin object of every variant and condition is
// built once with the real plugins of the build. Seeds: the shipped configs.
#include "ebnn/experiment/config.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // A real file, so the checks on reading (size limit, duplicate keys) run too.
    const auto file = ebnn::fuzz::write_scratch("experiment.json", ebnn::fuzz::as_text(data, size));
    ebnn::fuzz::expect_only_ebnn_errors(
        [&] { (void)ebnn::experiment::load_experiment(file, ebnn::fuzz::registry()); });
    return 0;
}
