#include "ebnn/model_file.hpp"

#include <cstring>
#include <new>
#include <sstream>
#include <stdexcept>

#include "ebnn/binary_io.hpp"
#include "ebnn/error.hpp"
#include "ebnn/files.hpp"
#include "ebnn/hash.hpp"
#include "ebnn/registry.hpp"

namespace ebnn {
namespace {

constexpr char kMagic[8] = {'E', 'B', 'N', 'N', 'M', 'O', 'D', 'L'};

template <class T>
T take(std::string_view& bytes, const std::string& file, const char* what) {
    if (bytes.size() < sizeof(T)) throw ModelFileError(file + ": truncated (ends inside the " + what + ")");
    T value;
    std::memcpy(&value, bytes.data(), sizeof(T));
    bytes.remove_prefix(sizeof(T));
    return value;
}

/// The header's fields, each type- and range-checked before it is used, so
/// a bad header is a ModelFileError naming the key, never a json exception.
LoadedModel parse_header(const nlohmann::json& header, const std::string& file) {
    const auto field = [&](const char* key) -> const nlohmann::json& {
        if (!header.contains(key)) throw ModelFileError(file + ": header: \"" + key + "\" is missing");
        return header[key];
    };
    const auto bad = [&](const char* key, const std::string& expected) {
        return ModelFileError(file + ": header: \"" + key + "\" must be " + expected + ", got " +
                              header[key].dump());
    };
    const auto dim = [&](const char* key) {
        const auto& v = field(key);
        if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > kMaxModelDim)
            throw bad(key, "an integer from 1 to " + std::to_string(kMaxModelDim));
        return static_cast<Index>(v.get<long long>());
    };
    LoadedModel result;
    const auto& plugin = field("plugin");
    if (!plugin.is_string() || !is_bare_plugin_name(plugin.get<std::string>()))
        throw bad("plugin", "a plugin name ([a-z0-9][a-z0-9_-]*, found on the plugin search path)");
    result.plugin_name = plugin.get<std::string>();
    result.spec.input_dim = dim("input_dim");
    result.spec.output_dim = dim("output_dim");
    if (!field("params").is_object()) throw bad("params", "an object");
    result.spec.params = header["params"];
    if (!field("seed").is_number_unsigned()) throw bad("seed", "an unsigned integer");
    result.spec.seed = header["seed"].get<std::uint64_t>();
    return result;
}

}  // namespace

bool is_bare_plugin_name(std::string_view name) {
    const auto lower_or_digit = [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'); };
    if (name.empty() || !lower_or_digit(name.front())) return false;
    for (char c : name)
        if (!lower_or_digit(c) && c != '_' && c != '-') return false;
    return true;
}

std::string model_file_bytes(const nlohmann::json& header, std::string_view payload) {
    const std::string header_text = header.dump();
    std::ostringstream out;
    out.write(kMagic, sizeof kMagic);
    binary::write<std::uint32_t>(out, kModelFileFormat);
    binary::write<std::uint64_t>(out, header_text.size());
    out << header_text;
    binary::write<std::uint64_t>(out, payload.size());
    out << payload;
    std::string bytes = std::move(out).str();
    const std::uint64_t checksum = fnv1a(bytes);
    bytes.append(reinterpret_cast<const char*>(&checksum), sizeof checksum);
    return bytes;
}

void save_model_file(const std::filesystem::path& path, const std::string& plugin_name,
                     const ApproximatorSpec& spec, const Approximator& model) {
    if (!is_bare_plugin_name(plugin_name))
        throw ModelFileError("cannot save " + path.string() + ": plugin '" + plugin_name +
                             "' is not a bare plugin name (save the plugin's registered name)");
    const nlohmann::json header = {{"plugin", plugin_name},
                                   {"input_dim", spec.input_dim},
                                   {"output_dim", spec.output_dim},
                                   {"params", spec.params},
                                   {"seed", spec.seed}};
    std::ostringstream payload;
    model.save(payload);
    write_file_atomically(path, model_file_bytes(header, std::move(payload).str()));
}

ModelFileContents read_model_file_contents(const std::filesystem::path& path) {
    const std::string file = path.string();
    std::string bytes;
    try {
        bytes = read_file(path);
    } catch (const Error& e) {
        throw ModelFileError(e.what());  // names the file already
    }
    std::string_view rest = bytes;
    if (rest.size() < sizeof kMagic || std::memcmp(rest.data(), kMagic, sizeof kMagic) != 0)
        throw ModelFileError(file + ": not an EBNN model file (bad magic)");
    rest.remove_prefix(sizeof kMagic);
    const auto format = take<std::uint32_t>(rest, file, "format version");
    if (format != kModelFileFormat)
        throw ModelFileError(file + ": model file format " + std::to_string(format) +
                             ", this program reads format " + std::to_string(kModelFileFormat));
    const auto header_size = take<std::uint64_t>(rest, file, "header size");
    if (header_size > rest.size()) throw ModelFileError(file + ": truncated (header)");
    const std::string_view header_text = rest.substr(0, header_size);
    rest.remove_prefix(header_size);
    const auto payload_size = take<std::uint64_t>(rest, file, "payload size");
    if (payload_size > rest.size() || rest.size() - payload_size != sizeof(std::uint64_t))
        throw ModelFileError(file + ": truncated or padded (payload size does not match the file)");
    const std::string_view payload = rest.substr(0, payload_size);
    rest.remove_prefix(payload_size);
    const auto stored = take<std::uint64_t>(rest, file, "checksum");
    if (stored != fnv1a(std::string_view(bytes).substr(0, bytes.size() - sizeof stored)))
        throw ModelFileError(file + ": checksum mismatch (the file is corrupt)");

    ModelFileContents contents;
    try {
        contents.header = nlohmann::json::parse(header_text);
    } catch (const nlohmann::json::exception& e) {
        throw ModelFileError(file + ": malformed header (not JSON): " + e.what());
    }
    if (!contents.header.is_object()) throw ModelFileError(file + ": malformed header (not a JSON object)");
    contents.payload = payload;
    return contents;
}

namespace {

/// The container and the header, checked against `expected` (except its
/// `plugin`); the model is left empty.
LoadedModel checked_header(const std::filesystem::path& path, const ModelFileContents& contents,
                           const ModelFileExpectation& expected) {
    const std::string file = path.string();
    LoadedModel result = parse_header(contents.header, file);
    const auto check_dim = [&](const char* key, Index got, Index want) {
        if (want > 0 && got != want)
            throw ModelFileError(file + ": header: \"" + key + "\" is " + std::to_string(got) + ", expected " +
                                 std::to_string(want));
    };
    check_dim("input_dim", result.spec.input_dim, expected.input_dim);
    check_dim("output_dim", result.spec.output_dim, expected.output_dim);
    return result;
}

}  // namespace

LoadedModel check_model_file(const std::filesystem::path& path, const ModelFileExpectation& expected) {
    return checked_header(path, read_model_file_contents(path), expected);
}

LoadedModel load_model_file(const std::filesystem::path& path, PluginRegistry& registry,
                            const ModelFileExpectation& expected) {
    const std::string file = path.string();
    const ModelFileContents contents = read_model_file_contents(path);
    LoadedModel result = checked_header(path, contents, expected);
    std::string plugin = result.plugin_name;
    if (!expected.plugin.empty()) {
        if (result.plugin_name != expected.plugin && result.plugin_name != registry.info(expected.plugin).name)
            throw ModelFileError(file + ": header: \"plugin\" is '" + result.plugin_name + "', expected '" +
                                 expected.plugin + "'");
        plugin = expected.plugin;
    }
    // Within the limits the plugin may still be asked for more memory than
    // there is (its params come from the header too): that is this file's
    // fault, not a bug, and so is a payload whose sizes do the same.
    try {
        result.model = registry.create_approximator(plugin, result.spec, file);
        std::istringstream in{contents.payload};
        try {
            result.model->load(in);
        } catch (const Error& e) {
            throw ModelFileError(file + ": " + e.what());  // whatever load() refuses, the file is bad
        }
    } catch (const std::bad_alloc&) {
        throw ModelFileError(file + ": the model it describes does not fit into memory");
    } catch (const std::length_error&) {
        throw ModelFileError(file + ": the model it describes does not fit into memory");
    }
    return result;
}

}  // namespace ebnn
