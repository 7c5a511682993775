#pragma once
// What the environment tests share: one plugin registry for the test program.
#include "ebnn/registry.hpp"

namespace ebnn::test {

inline PluginRegistry& registry() {
    static PluginRegistry r;
    return r;
}

}  // namespace ebnn::test
