// EBNN vs backprop on the cup concept, seeded; effects asserted with margins.
#include <catch2/catch.hpp>

#include "cup/experiment.hpp"
#include "cup_test_support.hpp"

using namespace ebnn;
using namespace ebnn::cup;

namespace {
const ExperimentResults& results() {
    static const ExperimentResults r = [] {
        PluginRegistry registry;
        return run_experiment(test::parse(test::small_config()), registry, nullptr);
    }();
    return r;
}
}  // namespace

TEST_CASE("the domain theories are as strong and as weak as intended") {
    const auto& r = results();
    REQUIRE(r.theories.size() == 2);
    for (const auto& q : r.theories) {
        INFO(q.theory << ": acc " << q.accuracy.mean << ", rms " << q.rms.mean);
        if (q.theory == "strong") CHECK(q.accuracy.mean > 0.97);
        else CHECK(q.accuracy.mean < 0.85);
    }
}

TEST_CASE("with a well-trained theory EBNN beats backprop clearly at small n") {
    for (std::size_t n : {4, 8}) {
        const auto& bp = results().at("backprop", n);
        const auto& eb = results().at("strong-lob", n);
        INFO("n = " << n << ": backprop acc " << bp.accuracy.mean << " rms " << bp.rms.mean << "; EBNN acc "
                    << eb.accuracy.mean << " rms " << eb.rms.mean);
        CHECK(eb.accuracy.mean > bp.accuracy.mean + 0.07);
        CHECK(eb.rms.mean < bp.rms.mean - 0.04);
        CHECK(eb.alpha.mean > 0.8);  // LOB* trusts an accurate theory
    }
}

TEST_CASE("with a weak theory LOB*-weighted EBNN is not clearly worse than backprop") {
    // Averaged over the n values: at one n the difference is mostly seed noise.
    double bp_acc = 0, bp_rms = 0, eb_acc = 0, eb_rms = 0, alpha = 0;
    for (std::size_t n : {4, 8}) {
        const auto& bp = results().at("backprop", n);
        const auto& eb = results().at("weak-lob", n);
        INFO("n = " << n << ": backprop acc " << bp.accuracy.mean << " rms " << bp.rms.mean << "; EBNN acc "
                    << eb.accuracy.mean << " rms " << eb.rms.mean << " alpha " << eb.alpha.mean);
        bp_acc += bp.accuracy.mean / 2;
        bp_rms += bp.rms.mean / 2;
        eb_acc += eb.accuracy.mean / 2;
        eb_rms += eb.rms.mean / 2;
        alpha += eb.alpha.mean / 2;
    }
    INFO("mean: backprop acc " << bp_acc << " rms " << bp_rms << "; EBNN acc " << eb_acc << " rms " << eb_rms);
    CHECK(eb_acc > bp_acc - 0.04);
    CHECK(eb_rms < bp_rms + 0.03);
    CHECK(alpha < 0.5);  // LOB* mostly ignores a poor theory's slopes
}
