#include "ebnn/model_file.hpp"

#include <cstring>
#include <sstream>

#include "ebnn/binary_io.hpp"
#include "ebnn/error.hpp"
#include "ebnn/files.hpp"
#include "ebnn/registry.hpp"

namespace ebnn {
namespace {

constexpr char kMagic[8] = {'E', 'B', 'N', 'N', 'M', 'O', 'D', 'L'};

std::uint64_t fnv1a(std::string_view bytes) {
    std::uint64_t h = 0xCBF29CE484222325ull;
    for (unsigned char c : bytes) h = (h ^ c) * 0x100000001B3ull;
    return h;
}

template <class T>
T take(std::string_view& bytes, const std::string& file, const char* what) {
    if (bytes.size() < sizeof(T)) throw ModelFileError(file + ": truncated (ends inside the " + what + ")");
    T value;
    std::memcpy(&value, bytes.data(), sizeof(T));
    bytes.remove_prefix(sizeof(T));
    return value;
}

}  // namespace

void save_model_file(const std::filesystem::path& path, const std::string& plugin_name,
                     const ApproximatorSpec& spec, const Approximator& model) {
    const nlohmann::json header = {{"plugin", plugin_name},
                                   {"input_dim", spec.input_dim},
                                   {"output_dim", spec.output_dim},
                                   {"params", spec.params},
                                   {"seed", spec.seed}};
    std::ostringstream payload;
    model.save(payload);
    const std::string header_text = header.dump();
    const std::string payload_text = std::move(payload).str();

    std::ostringstream out;
    out.write(kMagic, sizeof kMagic);
    binary::write<std::uint32_t>(out, kModelFileFormat);
    binary::write<std::uint64_t>(out, header_text.size());
    out << header_text;
    binary::write<std::uint64_t>(out, payload_text.size());
    out << payload_text;
    std::string bytes = std::move(out).str();
    const std::uint64_t checksum = fnv1a(bytes);
    bytes.append(reinterpret_cast<const char*>(&checksum), sizeof checksum);
    write_file_atomically(path, bytes);
}

LoadedModel load_model_file(const std::filesystem::path& path, PluginRegistry& registry) {
    const std::string file = path.string();
    const std::string bytes = read_file(path);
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

    LoadedModel result;
    try {
        const auto header = nlohmann::json::parse(header_text);
        result.plugin_name = header.at("plugin").get<std::string>();
        result.spec.input_dim = header.at("input_dim").get<Index>();
        result.spec.output_dim = header.at("output_dim").get<Index>();
        result.spec.params = header.at("params");
        result.spec.seed = header.at("seed").get<std::uint64_t>();
    } catch (const nlohmann::json::exception& e) {
        throw ModelFileError(file + ": malformed header: " + e.what());
    }
    result.model = registry.create_approximator(result.plugin_name, result.spec, file);
    std::istringstream in{std::string(payload)};
    try {
        result.model->load(in);
    } catch (const ModelFileError& e) {
        throw ModelFileError(file + ": " + e.what());
    }
    return result;
}

}  // namespace ebnn
