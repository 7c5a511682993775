#include "ebnn/experiment/csv.hpp"

#include <fmt/format.h>

#include "ebnn/error.hpp"

namespace ebnn::experiment {

std::string csv_field(std::string_view text) {
    if (text.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(text);
    std::string out = "\"";
    for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

std::vector<CsvRecord> read_csv_records(std::string_view text, const std::string& label) {
    std::vector<CsvRecord> out;
    CsvRecord record{1, {std::string()}};
    bool blank = true;  // nothing read yet on this record's line
    int line = 1;
    const auto fail = [&](int at, const std::string& what) {
        throw Error(fmt::format("{}: line {}: {}", label, at, what));
    };
    const auto end_record = [&] {
        if (!blank) out.push_back(std::move(record));
        record = CsvRecord{line + 1, {std::string()}};
        blank = true;
    };
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        std::string& field = record.fields.back();
        const bool line_break = c == '\n' || (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n');
        if (!line_break) blank = false;
        if (c == '"') {
            if (!field.empty()) fail(line, "a quote inside an unquoted field (quote the whole field, double the quote)");
            // A quoted field: up to the quote that is not doubled.
            const int opened = line;
            for (++i;; ++i) {
                if (i >= text.size()) fail(opened, "a quoted field is not closed");
                if (text[i] == '"') {
                    if (i + 1 < text.size() && text[i + 1] == '"') {
                        field += '"';
                        ++i;
                        continue;
                    }
                    break;
                }
                if (text[i] == '\n') ++line;
                field += text[i];
            }
            const std::size_t next = i + 1;
            if (next < text.size() && text[next] != ',' && text[next] != '\n' &&
                !(text[next] == '\r' && next + 1 < text.size() && text[next + 1] == '\n'))
                fail(line, "text after a quoted field's closing quote");
            continue;
        }
        if (c == ',') {
            record.fields.emplace_back();
        } else if (line_break) {
            if (c == '\r') ++i;
            end_record();
            ++line;
        } else {
            field += c;
        }
    }
    end_record();
    return out;
}

}  // namespace ebnn::experiment
