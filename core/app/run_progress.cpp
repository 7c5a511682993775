#include "run_progress.hpp"

#include <cmath>

#include <fmt/format.h>

namespace ebnn::app {

RunProgress::RunProgress(std::ostream& out, Verbosity verbosity, bool terminal, std::string prefix)
    : out_(out), verbosity_(verbosity), terminal_(terminal), prefix_(std::move(prefix)) {}

std::string RunProgress::format_duration(double seconds) {
    const long s = std::lround(std::max(0.0, seconds));
    if (s >= 3600) return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
    if (s >= 60) return fmt::format("{}m{:02}s", s / 60, s % 60);
    return fmt::format("{}s", s);
}

std::string RunProgress::status_line() const {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double share = episodes_total_ > 0 ? static_cast<double>(episodes_done_) / episodes_total_ : 1.0;
    const std::string eta = share > 0 && share < 1 ? format_duration(elapsed * (1 - share) / share) : "-";
    return fmt::format("{}units {}/{} | episodes {:.0f}% | elapsed {} | ETA {}", prefix_, done_, units_, 100 * share,
                       format_duration(elapsed), eta);
}

void RunProgress::clear_line() {
    if (terminal_ && line_open_) out_ << "\r\x1b[K";
    line_open_ = false;
}

void RunProgress::draw() {
    if (!terminal_) return;
    out_ << "\r" << status_line() << "\x1b[K" << std::flush;
    line_open_ = true;
}

void RunProgress::start(std::size_t units, std::size_t kept, long long episodes) {
    units_ = units;
    done_ = kept;
    episodes_total_ = episodes;
    if (verbosity_ == Verbosity::quiet) return;
    if (kept > 0) out_ << prefix_ << fmt::format("resuming: {} of {} units are done and kept\n", kept, units);
    draw();
}

void RunProgress::episode(const experiment::RunResult& run, const experiment::EpisodeRecord& e, int episodes) {
    ++episodes_done_;
    if (verbosity_ == Verbosity::quiet) return;
    if (verbosity_ == Verbosity::verbose) {
        clear_line();
        out_ << prefix_
             << fmt::format("{:<24} seed {:<4} episode {:>4}/{:<4} steps {:>4} return {:>6.1f} | test success "
                            "{:.2f} steps {:>5.1f} | alpha {:.2f} | {:.2f} s\n",
                            run.variant, run.seed, e.episode, episodes, e.steps, e.total_reward, e.test_success,
                            e.test_mean_steps, e.mean_alpha, e.seconds);
    }
    draw();
}

void RunProgress::unit_done(const experiment::RunResult& run, std::size_t done, std::size_t units) {
    done_ = done;
    units_ = units;
    if (verbosity_ == Verbosity::quiet) return;
    if (terminal_ && verbosity_ != Verbosity::verbose) return draw();
    clear_line();
    const double final_success = run.episodes.empty() ? 0.0 : run.episodes.back().test_success;
    out_ << status_line()
         << fmt::format(" | done: {} seed {} (test success {:.2f})\n", run.variant, run.seed, final_success)
         << std::flush;
    draw();
}

void RunProgress::message(const std::string& text) {
    if (verbosity_ == Verbosity::quiet) return;
    clear_line();
    out_ << prefix_ << text << "\n" << std::flush;
    draw();
}

void RunProgress::finish() {
    if (terminal_ && line_open_) out_ << "\n" << std::flush;
    line_open_ = false;
}

}  // namespace ebnn::app
