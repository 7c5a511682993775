#pragma once
// What `ebnn run` tells a person while it runs, on stderr (results go to
// stdout): one status line with the units done, the share of the episodes
// and an estimate of the time left, redrawn in place on a terminal and
// written once per finished unit otherwise; messages while domain theories
// train; with --verbose also one line per episode.
#include <chrono>
#include <cstddef>
#include <ostream>
#include <string>

#include "ebnn/experiment/results.hpp"

namespace ebnn::app {

enum class Verbosity { quiet, normal, verbose };

class RunProgress {
public:
    /// `prefix` goes before every line ("rank 1: " under MPI, else "").
    RunProgress(std::ostream& out, Verbosity verbosity, bool terminal, std::string prefix = {});

    void start(std::size_t units, std::size_t kept, long long episodes);
    void episode(const experiment::RunResult& run, const experiment::EpisodeRecord& last, int episodes);
    void unit_done(const experiment::RunResult& run, std::size_t done, std::size_t units);
    void message(const std::string& text);
    /// Ends the status line (a newline after the last redraw on a terminal).
    void finish();

    /// "1h02m", "3m05s", "42s": a duration for the status line.
    static std::string format_duration(double seconds);

private:
    std::string status_line() const;
    void draw();
    void clear_line();

    std::ostream& out_;
    Verbosity verbosity_;
    bool terminal_;
    std::string prefix_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    std::size_t units_ = 0, done_ = 0;
    long long episodes_total_ = 0, episodes_done_ = 0;
    bool line_open_ = false;
};

}  // namespace ebnn::app
