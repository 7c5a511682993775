// Prints the schema folder and the plugin search path of the linked core.
#include <iostream>

#include <ebnn/json_schema.hpp>
#include <ebnn/registry.hpp>
#include <ebnn/version.hpp>

int main() {
    std::cout << "version " << ebnn::kVersion << "\n";
    std::cout << "schemas " << ebnn::schema_dir().string() << "\n";
    for (const auto& dir : ebnn::PluginRegistry::default_search_path()) std::cout << "plugins " << dir.string() << "\n";
}
