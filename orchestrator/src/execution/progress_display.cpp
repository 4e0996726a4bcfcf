#include "sweep/orchestrator/execution/progress_display.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <ostream>

#include "sweep/orchestrator/config/text_format.hpp"

namespace sweep::orchestrator {
namespace {

std::string summary_line(const ProgressSnapshot& s) {
  std::string line = std::to_string(s.done) + "/" + std::to_string(s.total) + " runs done, " +
                     std::to_string(s.running.size()) + " running";
  if (s.failed) line += ", " + std::to_string(s.failed) + " failed";
  if (s.blocked) line += ", " + std::to_string(s.blocked) + " blocked";
  line += ", elapsed " + format_duration(s.elapsed_s);
  if (s.eta_s) line += ", ETA " + format_duration(*s.eta_s);
  return line;
}

std::string run_line(const InFlightRun& r) {
  char text[96];
  std::snprintf(text, sizeof text, " %3.0f%%  t = %.1f s  (%d thread%s)", 100 * r.fraction,
                r.sim_time_s, r.threads, r.threads == 1 ? "" : "s");
  return "  " + r.label + text;
}

class TerminalDisplay : public ProgressDisplay {
 public:
  TerminalDisplay(std::ostream& out, int columns) : out_(out), columns_(columns) {}
  void message(const std::string& line) override {
    erase();
    out_ << line << "\n";
    out_.flush();
  }
  void run_started(const std::string&, int, const ProgressSnapshot& now) override { tick(now); }
  void run_finished(const std::string& label, const std::string& outcome,
                    const ProgressSnapshot& now) override {
    erase();
    out_ << label << ": " << outcome << "\n";
    draw(now);
  }
  void tick(const ProgressSnapshot& now) override {
    erase();
    draw(now);
  }
  void close(const ProgressSnapshot& now) override {
    erase();
    out_ << summary_line(now) << "\n";
    out_.flush();
  }

 private:
  // Moves up over the block drawn last and clears to the end of the screen.
  void erase() {
    if (lines_ > 0) out_ << "\x1b[" << lines_ << "F\x1b[J";
    lines_ = 0;
  }
  void draw(const ProgressSnapshot& now) {
    out_ << "\x1b[1m" << fit(summary_line(now)) << "\x1b[0m\n";
    lines_ = 1;
    for (const InFlightRun& r : now.running) {
      out_ << fit(run_line(r)) << "\n";
      ++lines_;
    }
    out_.flush();
  }
  // A wrapped line would throw off the count of lines to erase.
  std::string fit(const std::string& line) const {
    const std::size_t width = static_cast<std::size_t>(std::max(columns_ - 1, 20));
    return line.size() <= width ? line : line.substr(0, width - 3) + "...";
  }
  std::ostream& out_;
  int columns_;
  int lines_ = 0;
};

class LogDisplay : public ProgressDisplay {
 public:
  explicit LogDisplay(std::ostream& out) : out_(out) {}
  void message(const std::string& line) override { log(line); }
  void run_started(const std::string& label, int threads, const ProgressSnapshot&) override {
    log("start " + label + " (" + std::to_string(threads) + " thread" + (threads == 1 ? "" : "s") +
        ")");
  }
  void run_finished(const std::string& label, const std::string& outcome,
                    const ProgressSnapshot& now) override {
    log(label + ": " + outcome + " [" + summary_line(now) + "]");
  }
  void tick(const ProgressSnapshot& now) override {
    // A line a minute is enough for a log file.
    if (now.elapsed_s - last_tick_s_ < 60) return;
    last_tick_s_ = now.elapsed_s;
    log(summary_line(now));
  }
  void close(const ProgressSnapshot& now) override { log(summary_line(now)); }

 private:
  void log(const std::string& line) {
    const std::time_t t = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%H:%M:%S", std::localtime(&t));
    out_ << "[" << stamp << "] " << line << "\n";
    out_.flush();
  }
  std::ostream& out_;
  double last_tick_s_ = 0;
};

}  // namespace

std::unique_ptr<ProgressDisplay> make_progress_display(std::ostream& out, bool terminal) {
  if (terminal) {
    struct winsize size {};
    const int columns =
        ::ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0 ? size.ws_col : 80;
    return std::make_unique<TerminalDisplay>(out, columns);
  }
  return std::make_unique<LogDisplay>(out);
}

}  // namespace sweep::orchestrator
