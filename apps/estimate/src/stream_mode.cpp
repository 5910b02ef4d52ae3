#include "contactid/app/stream_mode.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>

#include "contactid/app/stream_json.hpp"
#include "contactid/app/task_binding.hpp"
#include "contactid/errors.hpp"
#include "contactid/io/pose_io.hpp"
#include "contactid/stream/stream_engine.hpp"
#include "contactid/task/sample_durations.hpp"

namespace contactid::app {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int signal) { g_stop_signal = signal; }

// SIGINT and SIGTERM are blocked except while waiting for input (ppoll
// unblocks them atomically), so a signal never cuts a line in half and is
// never missed between the check and the wait.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
    sigset_t block;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    sigprocmask(SIG_BLOCK, &block, &waiting_mask_);
    sigdelset(&waiting_mask_, SIGINT);
    sigdelset(&waiting_mask_, SIGTERM);
  }
  ~StopSignals() {
    sigset_t unblock;
    sigemptyset(&unblock);
    sigaddset(&unblock, SIGINT);
    sigaddset(&unblock, SIGTERM);
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    sigprocmask(SIG_UNBLOCK, &unblock, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  const sigset_t* waiting_mask() const { return &waiting_mask_; }
  bool stopped() const { return g_stop_signal != 0; }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
  sigset_t waiting_mask_{};
};

// Lines of a file descriptor as they arrive. A line is kept only until it is
// complete, so memory is bounded by the longest line, not the stream.
class LineSource {
 public:
  static constexpr std::size_t kMaxLine = 1 << 20;

  LineSource(int fd, std::string source, const StopSignals& signals)
      : fd_(fd), source_(std::move(source)), signals_(signals) {}

  /// The next line without its "\n"; nullopt at the end of input or when a
  /// stop signal arrived while waiting.
  std::optional<std::string_view> next() {
    for (;;) {
      if (const auto nl = pending_.find('\n', scanned_); nl != std::string::npos) {
        line_.assign(pending_, 0, nl);
        pending_.erase(0, nl + 1);
        scanned_ = 0;
        ++lines_;
        return std::string_view(line_);
      }
      scanned_ = pending_.size();
      if (pending_.size() > kMaxLine)
        throw InputError(source_, lines_ + 1, "line longer than 1 MiB (no line break)");
      if (eof_) {
        if (pending_.empty()) return std::nullopt;
        line_.swap(pending_);  // a last line without a line break
        pending_.clear();
        scanned_ = 0;
        ++lines_;
        return std::string_view(line_);
      }
      if (!fill()) return std::nullopt;
    }
  }

 private:
  // Waits for input; false when a stop signal came first.
  bool fill() {
    if (signals_.stopped()) return false;
    pollfd p{fd_, POLLIN, 0};
    const int ready = ppoll(&p, 1, nullptr, signals_.waiting_mask());
    if (ready < 0) {
      if (errno == EINTR) return !signals_.stopped();
      throw InputError(source_, 0, std::string("cannot read: ") + std::strerror(errno));
    }
    char buffer[65536];
    const ssize_t n = read(fd_, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) return true;
      throw InputError(source_, 0, std::string("cannot read: ") + std::strerror(errno));
    }
    if (n == 0) eof_ = true;
    pending_.append(buffer, static_cast<std::size_t>(n));
    return true;
  }

  int fd_;
  std::string source_;
  const StopSignals& signals_;
  std::string pending_, line_;
  std::size_t scanned_ = 0, lines_ = 0;
  bool eof_ = false;
};

// Samples that give the sampling period when the task's durations are in
// seconds (their median step, as common_sample_period takes it).
constexpr std::size_t kRateSamples = 11;

// The segmentation window against the input's rate: the warning file mode
// gives (sample_durations.hpp), once, as soon as the first samples have
// given the rate (at 500 Hz the paper's 30 samples span 0.06 s and score
// noise, not motion).
class WindowSpanCheck {
 public:
  WindowSpanCheck(std::string source, std::ostream& err) : err_(err) {
    first_.source = std::move(source);
  }

  /// Checks `settings` against samples already collected; no-op after the
  /// first check or when fewer than 2 samples give no rate.
  void check(const SegmentationSettings& settings, const Trajectory& first) {
    if (done_ || first.size() < 2) return;
    done_ = true;
    if (const auto warning = short_window_warning(settings, first))
      err_ << "warning: " << *warning << '\n';
  }

  /// Collects samples until kRateSamples of them give the rate, then checks.
  void watch(const SegmentationSettings& settings, const PoseSample& sample) {
    if (done_) return;
    first_.samples.push_back(sample);
    if (first_.size() >= kRateSamples) check(settings, first_);
  }

  /// An input shorter than kRateSamples: checked with what came.
  void finish(const SegmentationSettings& settings) { check(settings, first_); }

 private:
  std::ostream& err_;
  Trajectory first_;
  bool done_ = false;
};

}  // namespace

int run_stream(const StreamRequest& request, std::ostream& out, std::ostream& err) {
  std::vector<std::filesystem::path> dirs(request.plugin_dirs.begin(), request.plugin_dirs.end());
  const Registry registry(dirs);
  const TaskConfig task = load_task_config(request.task);
  for (const auto& w : task.warnings) err << "warning: " << w << '\n';
  if (task.segmentation.method == SegmentationMethod::paper)
    err << "warning: " << task.source
        << ": the streaming mode scores with the likelihood method; segmentation.method: paper "
           "applies to file input only\n";
  std::vector<StateModel> states = bind_task(task, registry);

  const std::string source = request.input.empty() ? "<stdin>" : request.input;
  int fd = 0;
  if (!request.input.empty()) {
    fd = open(request.input.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw InputError(request.input, 0, "cannot open the file");
  }
  struct CloseFd {
    int fd;
    ~CloseFd() {
      if (fd > 0) close(fd);
    }
  } close_fd{fd};

  // Durations in seconds need the sampling period: the engine is made once
  // the first kRateSamples samples have given it (their lines follow then).
  const bool in_seconds = needs_sample_period(task.segmentation);
  WindowSpanCheck window_check(source, err);
  std::optional<stream::StreamEngine> engine;
  auto make_engine = [&](const Trajectory* early) {
    TaskConfig resolved = task;
    if (early && early->size() >= 2) {
      const double period = common_sample_period({*early});
      resolved.segmentation = at_sample_period(task.segmentation, period);
      err << describe_durations(resolved.segmentation, period) << " (from the first "
          << early->size() << " samples)\n";
      window_check.check(resolved.segmentation, *early);
    }
    stream::StreamSetup setup = stream::stream_setup(resolved, std::move(states));
    if (!request.prior.empty()) apply_prior(request.prior, setup);
    engine.emplace(std::move(setup));
  };
  if (request.prior.empty())
    err << "warning: no --prior: states and posteriors only; the parameter estimates are "
           "withheld (docs/streaming.md)\n";
  if (!in_seconds) make_engine(nullptr);

  const StopSignals signals;
  LineSource lines(fd, source, signals);
  io::PoseCsvLineReader reader(source);
  const std::size_t every = std::max<std::size_t>(request.every, 1);
  PoseSample sample, last;
  bool any = false;
  auto take = [&](const PoseSample& s, const std::string* label) {
    engine->push(to_matrix(s));
    if (engine->last().sample % every == 0) {
      out << sample_line(*engine, s, label).dump() << '\n';
      out.flush();
    }
  };
  Trajectory early;  // only while the engine waits for the sampling period
  early.source = source;
  auto start_with_early = [&]() {
    make_engine(&early);
    for (std::size_t i = 0; i < early.size(); ++i)
      take(early.samples[i], early.has_labels() ? &early.labels[i] : nullptr);
    early = Trajectory{};
  };
  while (const auto line = lines.next()) {
    if (!reader.feed(*line, sample)) continue;
    last = sample;
    any = true;
    if (!engine) {
      early.samples.push_back(sample);
      if (reader.has_label()) early.labels.push_back(reader.label());
      if (early.size() >= kRateSamples) start_with_early();
      continue;
    }
    // Durations in samples: the engine runs from the first sample; the
    // window is checked once the rate is known.
    if (!in_seconds) window_check.watch(task.segmentation, sample);
    take(sample, reader.has_label() ? &reader.label() : nullptr);
  }
  const bool interrupted = signals.stopped();
  if (!interrupted) reader.finish();  // no samples at all: the file reader's error
  if (!engine) start_with_early();
  if (!in_seconds) window_check.finish(task.segmentation);
  if (!engine->finish())
    err << "warning: " << source << ": the pose noise could not be estimated from the "
        << engine->samples() << " samples read; no state was scored\n";
  out << final_line(*engine, interrupted ? "interrupted" : "end of input", any ? &last : nullptr)
             .dump()
      << '\n';
  out.flush();
  return 0;
}

}  // namespace contactid::app
