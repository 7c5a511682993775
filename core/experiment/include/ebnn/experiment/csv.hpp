#pragma once
// CSV fields as the result files write them (RFC 4180): a field holding a
// comma, a quote or a line break is quoted, its quotes doubled. The reader
// takes back exactly that, and refuses anything else.
#include <string>
#include <string_view>
#include <vector>

namespace ebnn::experiment {

/// `text` as one CSV field: unchanged, or quoted when it needs to be.
std::string csv_field(std::string_view text);

/// One record of a CSV text and the line it starts on (1-based).
struct CsvRecord {
    int line = 0;
    std::vector<std::string> fields;
};

/// The records of `text`: quoted fields may hold commas, doubled quotes and
/// line breaks; a line break is "\n" or "\r\n"; blank lines are skipped.
/// Throws Error "<label>: line N: ..." for a quote inside an unquoted
/// field, text after a closing quote, or a quote left open.
std::vector<CsvRecord> read_csv_records(std::string_view text, const std::string& label);

}  // namespace ebnn::experiment
