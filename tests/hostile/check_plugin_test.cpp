// `ebnn check-plugin` on what a plugin author gets wrong: a missing plugin,
// bad --params and the wrong kind of plugin are one error each (they used to
// print 16-19 FAIL lines); environments get their own checks; the checks run
// inside the `ebnn` program measure what they claim (heap allocations).
#include <catch2/catch.hpp>

#include "hostile.hpp"

using namespace ebnn::hostile;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

Outcome check_plugin(const ScratchDir& dir, std::vector<std::string> args) {
    args.insert(args.begin(), {"--plugin-path", test_plugin_dir().string(), "check-plugin"});
    return run(ebnn_program(), args, dir.path, 120);
}

}  // namespace

TEST_CASE("check-plugin: a missing plugin is one error naming it") {
    ScratchDir dir("check-missing");
    const auto outcome = check_plugin(dir, {"no-such-plugin"});
    INFO(outcome.out << outcome.err);
    CHECK(outcome.exit_code == 2);
    CHECK_THAT(outcome.err, StartsWith("ebnn: error: "));
    CHECK_THAT(outcome.err, Contains("no-such-plugin"));
    CHECK_THAT(outcome.out, !Contains("FAIL"));
    CHECK(snapshot(dir.path).empty());
}

TEST_CASE("check-plugin: --params that do not validate are one error naming the key") {
    ScratchDir dir("check-params");
    for (const std::string params : {R"({"ridge": -1})", R"({"no_such_key": 1})"}) {
        const auto outcome = check_plugin(dir, {"sdk-faulty", "--params", params});
        INFO(params << "\n" << outcome.out << outcome.err);
        CHECK(outcome.exit_code == 2);
        CHECK_THAT(outcome.err, StartsWith("ebnn: error: "));
        CHECK_THAT(outcome.err, Contains("--params"));
        CHECK_THAT(outcome.out, !Contains("FAIL"));
    }
    const auto env = check_plugin(dir, {"sdk-faulty-env", "--params", R"({"max_steps": 0})"});
    INFO(env.out << env.err);
    CHECK(env.exit_code == 2);
    CHECK_THAT(env.err, StartsWith("ebnn: error: ") && Contains("max_steps"));
    CHECK(snapshot(dir.path).empty());
}

TEST_CASE("check-plugin: the shipped environments get the environment checks and pass") {
    ScratchDir dir("check-env");
    for (const std::string name : {"simworld", "xavier"}) {
        const auto outcome = check_plugin(dir, {name});
        INFO(outcome.out << outcome.err);
        CHECK(outcome.exit_code == 0);
        CHECK_THAT(outcome.out, Contains("reset determinism") && Contains("step cap") &&
                                    Contains("thread independence") && Contains("CONFORMS"));
        CHECK_THAT(outcome.out, !Contains("FAIL"));
    }
    CHECK(snapshot(dir.path).empty());
}

TEST_CASE("check-plugin: a broken environment fails its check, exit 1") {
    ScratchDir dir("check-env-broken");
    const auto outcome = check_plugin(dir, {"sdk-faulty-env", "--params", R"({"defect": "ignores_cap"})"});
    INFO(outcome.out << outcome.err);
    CHECK(outcome.exit_code == 1);
    CHECK_THAT(outcome.out, Contains("FAIL  step cap") && Contains("DOES NOT CONFORM"));
}

TEST_CASE("check-plugin: inside the ebnn program, an allocating vjp fails the allocation check") {
    ScratchDir dir("check-alloc");
    const auto broken = check_plugin(dir, {"sdk-faulty", "--params", R"({"defect": "vjp_allocates"})"});
    INFO(broken.out << broken.err);
    CHECK(broken.exit_code == 1);
    CHECK_THAT(broken.out, Contains("FAIL  no allocation in const methods") && Contains("vjp ("));
    const auto fine = check_plugin(dir, {"sdk-faulty"});
    INFO(fine.out << fine.err);
    CHECK(fine.exit_code == 0);
    CHECK_THAT(fine.out, Contains("PASS  no allocation in const methods") && !Contains("not measured"));
}

TEST_CASE("check-plugin: --check runs the named checks alone, an unknown name is one error listing the valid ones") {
    ScratchDir dir("check-only");
    const auto one = check_plugin(dir, {"sdk-faulty-env", "--params", R"({"defect": "ignores_cap"})",
                                        "--check", "step cap"});
    INFO(one.out << one.err);
    CHECK(one.exit_code == 1);
    CHECK_THAT(one.out, Contains("FAIL  step cap") && !Contains("reset determinism"));
    const auto unknown = check_plugin(dir, {"sdk-faulty", "--check", "no such check"});
    INFO(unknown.out << unknown.err);
    CHECK(unknown.exit_code == 2);
    CHECK_THAT(unknown.err, StartsWith("ebnn: error: ") && Contains("no such check") && Contains("value fit"));
    CHECK_THAT(unknown.out, !Contains("PASS") && !Contains("FAIL"));
    CHECK(snapshot(dir.path).empty());
}
