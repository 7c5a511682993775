#include "ebnn/binary_io.hpp"

#include <limits>

namespace ebnn::binary {

void write_matrix(std::ostream& out, const Matrix& m) {
    write<std::int64_t>(out, m.rows());
    write<std::int64_t>(out, m.cols());
    out.write(reinterpret_cast<const char*>(m.data()),
              static_cast<std::streamsize>(m.size() * static_cast<Index>(sizeof(double))));
}

Matrix read_matrix(std::istream& in, Index max_elements) {
    const auto rows = read<std::int64_t>(in);
    const auto cols = read<std::int64_t>(in);
    // Each dimension is bounded too: a 0 x 2^40 matrix holds no doubles, yet
    // every loop over its columns would run 2^40 times.
    if (rows < 0 || cols < 0 || rows > max_elements || cols > max_elements ||
        (rows > 0 && cols > max_elements / rows))
        throw ModelFileError("model payload holds a matrix of implausible size " +
                             std::to_string(rows) + " x " + std::to_string(cols));
    Matrix m(rows, cols);
    if (!in.read(reinterpret_cast<char*>(m.data()),
                 static_cast<std::streamsize>(m.size() * static_cast<Index>(sizeof(double)))))
        throw ModelFileError("model payload ends inside a matrix");
    return m;
}

void write_string(std::ostream& out, const std::string& s) {
    write<std::uint64_t>(out, s.size());
    out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

std::string read_string(std::istream& in, std::size_t max_size) {
    const auto size = read<std::uint64_t>(in);
    if (size > max_size) throw ModelFileError("model payload holds an implausibly long string");
    std::string s(size, '\0');
    if (!in.read(s.data(), static_cast<std::streamsize>(size)))
        throw ModelFileError("model payload ends inside a string");
    return s;
}

void expect_end(std::istream& in) {
    if (in.peek() != std::char_traits<char>::eof())
        throw ModelFileError("model payload has trailing bytes");
}

}  // namespace ebnn::binary
