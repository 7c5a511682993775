#pragma once
// Little helpers for plugin save()/load(): exact binary round trips of
// scalars and Eigen matrices, with errors instead of silent short reads.
#include <cstdint>
#include <istream>
#include <ostream>
#include <string>

#include "ebnn/error.hpp"
#include "ebnn/types.hpp"

namespace ebnn::binary {

template <class T>
void write(std::ostream& out, const T& value) {
    out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <class T>
T read(std::istream& in) {
    T value{};
    if (!in.read(reinterpret_cast<char*>(&value), sizeof(T)))
        throw ModelFileError("model payload ends early");
    return value;
}

void write_matrix(std::ostream& out, const Matrix& m);
/// Refuses matrices larger than `max_elements` (guards against corrupt sizes).
Matrix read_matrix(std::istream& in, Index max_elements = Index{1} << 26);
void write_string(std::ostream& out, const std::string& s);
std::string read_string(std::istream& in, std::size_t max_size = std::size_t{1} << 20);

/// Expect the stream to be exhausted; throws ModelFileError otherwise.
void expect_end(std::istream& in);

}  // namespace ebnn::binary
