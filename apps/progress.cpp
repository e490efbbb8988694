#include "progress.h"

#include <fmt/format.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "output.h"

namespace shipstab::cli {

namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kTerminalDelay = std::chrono::milliseconds(500);  // short runs stay silent
constexpr auto kTerminalPeriod = std::chrono::milliseconds(250);
constexpr auto kPlainPeriod = std::chrono::seconds(2);

std::string duration_text(double seconds) {
  if (!(seconds < 1e9)) return "?";
  if (seconds < 10.0) return fmt::format("{:.1f} s", seconds);
  const long s = std::lround(seconds);
  if (s < 60) return fmt::format("{} s", s);
  if (s < 3600) return fmt::format("{} min {} s", s / 60, s % 60);
  return fmt::format("{} h {} min", s / 3600, (s % 3600) / 60);
}

bool stderr_is_terminal() {
  if (::isatty(STDERR_FILENO) != 1) return false;
  const char* term = std::getenv("TERM");
  return term == nullptr || std::strcmp(term, "dumb") != 0;
}

std::size_t terminal_columns() {
  winsize ws{};
  if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 1) return ws.ws_col - 1U;
  return 119;  // size unknown (a pty nobody sized)
}

}  // namespace

void add_progress_options(CLI::App& verb, ProgressOptions& options) {
  auto* quiet = verb.add_flag("--quiet,-q", options.quiet, "No progress line on stderr");
  verb.add_flag("--progress", options.progress,
                "Progress on stderr even when it is not a terminal (a plain line every 2 s)")
      ->excludes(quiet);
}

ProgressStyle progress_style(const ProgressOptions& options, bool terminal) {
  if (options.quiet) return ProgressStyle::kOff;
  if (terminal) return ProgressStyle::kTerminal;
  return options.progress ? ProgressStyle::kPlain : ProgressStyle::kOff;
}

std::string progress_text(std::string_view label, double done, double total, std::string_view unit,
                          double seconds, bool finished) {
  const double rate = seconds > 0.0 ? done / seconds : 0.0;
  if (total <= 0.0)
    return fmt::format("shipstab {}: {} {}", label, finished ? "done in" : "running,",
                       duration_text(seconds));
  if (finished)
    return fmt::format("shipstab {}: 100% ({:.0f} {}) in {}, {:.3g} {}/s", label, done, unit,
                       duration_text(seconds), rate, unit);
  const double fraction = std::min(done / total, 1.0);
  std::string text = fmt::format("shipstab {}: {:.1f}% ({:.0f}/{:.0f} {})", label, 100.0 * fraction,
                                 done, total, unit);
  if (rate > 0.0)
    text += fmt::format(", {:.3g} {}/s, {} left", rate, unit, duration_text((total - done) / rate));
  return text;
}

Progress::Progress(std::string label, double total, std::string unit,
                   const ProgressOptions& options)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      style_(progress_style(options, stderr_is_terminal())),
      forced_(options.progress),
      start_(Clock::now()) {
  if (style_ != ProgressStyle::kOff) ticker_ = std::thread([this] { tick_loop(); });
}

Progress::~Progress() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (ticker_.joinable()) ticker_.join();
  if (shown_ && style_ == ProgressStyle::kTerminal) write_stderr("\r\x1b[K");  // cut short
  shown_ = false;
}

void Progress::finish() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (ticker_.joinable()) ticker_.join();
  if (style_ == ProgressStyle::kPlain || shown_ || forced_) draw(true);
  shown_ = false;
}

void Progress::tick_loop() {
  auto next = start_ + (style_ == ProgressStyle::kTerminal ? kTerminalDelay : kPlainPeriod);
  std::unique_lock lock(mutex_);
  while (!wake_.wait_until(lock, next, [this] { return stop_; })) {
    draw(false);
    next += style_ == ProgressStyle::kTerminal ? kTerminalPeriod : kPlainPeriod;
    if (next < Clock::now()) next = Clock::now();
  }
}

void Progress::draw(bool final_line) {
  const double seconds = std::chrono::duration<double>(Clock::now() - start_).count();
  const double done = final_line && total_ > 0.0 ? total_ : done_.load(std::memory_order_relaxed);
  std::string text = progress_text(label_, done, total_, unit_, seconds, final_line);
  if (style_ == ProgressStyle::kPlain) {
    write_stderr(text + "\n");
  } else {
    if (text.size() > terminal_columns()) text.resize(terminal_columns());
    write_stderr("\r" + text + "\x1b[K" + (final_line ? "\n" : ""));
  }
  shown_ = true;
}

}  // namespace shipstab::cli
