// Cup rule files (examples/cup, ebnn::cup): the Horn-clause parser and its
// checks, then what `ebnn-cup ebl` does with a theory that parses: prove
// "is_cup" for each Fig. 1(a) example, print the proofs, learn rules and
// check them on generated objects. Exponential proofs show up as timeouts
// (-timeout). Seeds: the shipped rule files.
#include <sstream>

#include "cup/ebl_demo.hpp"
#include "cup/features.hpp"
#include "cup/horn.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace ebnn::cup;
    static const std::vector<std::string> features = feature_list();
    ebnn::fuzz::expect_only_ebnn_errors([&] {
        const auto theory = HornTheory::parse(ebnn::fuzz::as_text(data, size), "fuzz.rules", features);
        if (!theory.has_rules_for("is_cup")) return;
        std::ostringstream out;
        const auto outcome = run_ebl(theory, figure1_examples(), out);
        print_rule_check(out, check_rules(outcome.memory, 1, 16));
    });
    return 0;
}
