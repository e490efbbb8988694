// Progress of a long-running verb, on stderr only (never stdout).
//
//  - stderr a terminal (and TERM not "dumb"): one updating line "shipstab VERB: 42.0% 1.2e+05
//    points/s, 3 s left", redrawn at most 4 times a second, shown once the run has lasted 0.5 s,
//    and left as a final "done" line when the run ends (always with --progress).
//  - stderr not a terminal: nothing, unless --progress: then a plain line every 2 s and at the end.
//  - --quiet: nothing.
//
// Thread-safe: advance() is one relaxed atomic add, so workers may call it per point; a ticker
// thread (started only when something is displayed) formats and writes the line.
//
// Adopting it in a verb takes one line at registration and one where the work runs:
//   add_progress_options(*verb, args->progress);
//   Progress progress("sweep", total_points, "points", args->progress);  ... progress.advance(n);
// A total of 0 is an indeterminate run (elapsed time only, for solvers without a known length).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

namespace CLI {
class App;
}

namespace shipstab::cli {

/// --quiet and --progress of one verb.
struct ProgressOptions {
  bool quiet{false};     ///< --quiet: no progress at all
  bool progress{false};  ///< --progress: progress even when stderr is not a terminal
};
/// Adds --quiet and --progress (mutually exclusive) to a verb.
void add_progress_options(CLI::App& verb, ProgressOptions& options);

/// How the progress is shown, from the options and stderr.
enum class ProgressStyle { kOff, kTerminal, kPlain };
ProgressStyle progress_style(const ProgressOptions& options, bool stderr_is_terminal);

/// The text of one progress report (no newline, no control characters): "shipstab VERB:
/// 42.0% (420/1000 points), 1.2e+05 points/s, 3 s left" or, total 0, "shipstab VERB: 12 s".
std::string progress_text(std::string_view label, double done, double total, std::string_view unit,
                          double seconds, bool finished);

class Progress {
 public:
  /// `label`: the verb; `total`: work units of the run (0: indeterminate); `unit`: their name.
  Progress(std::string label, double total, std::string unit, const ProgressOptions& options);
  ~Progress();  ///< stops the ticker; a run cut short by an exception leaves no "done" line
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Adds `n` units of work done (any thread).
  void advance(double n = 1.0) { done_.fetch_add(n, std::memory_order_relaxed); }
  /// Sets the work done (any thread).
  void set(double done) { done_.store(done, std::memory_order_relaxed); }
  /// The run completed: the final line (if anything was shown or --progress), ticker stopped.
  void finish();

 private:
  void tick_loop();
  void draw(bool final_line);

  std::string label_, unit_;
  double total_;
  ProgressStyle style_;
  bool forced_;  ///< --progress: the final line even after a short run
  std::atomic<double> done_{0.0};
  std::chrono::steady_clock::time_point start_;
  bool shown_{false};  ///< ticker thread only (and finish() after join)
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_{false};
  std::thread ticker_;
};

}  // namespace shipstab::cli
