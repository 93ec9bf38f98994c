#include "stop_on_signal.hpp"

#include <unistd.h>

#include <csignal>
#include <cstring>

#include "torq/io/json.hpp"

namespace torq::cli {
namespace {

volatile std::sig_atomic_t g_received = 0;
struct sigaction g_previous_interrupt, g_previous_terminate;

void write_to_stderr(const char* text) {
  // write(2) is async-signal-safe; std::cerr is not.
  const ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
  (void)ignored;
}

void on_signal(int signal) {
  if (g_received != 0) {
    // The second signal: at once, by the signal itself, so that the parent sees it.
    io::remove_temporary_output_file();
    write_to_stderr("\ntorq: stopped at once (second signal)\n");
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  g_received = signal;
  write_to_stderr(signal == SIGINT ? "\ntorq: SIGINT: stopping after this iteration "
                                     "(again to stop at once)\n"
                                   : "\ntorq: SIGTERM: stopping after this iteration "
                                     "(again to stop at once)\n");
}

}  // namespace

StopOnSignal::StopOnSignal(std::function<bool(const IterationRecord&)>& on_iteration) {
  g_received = 0;
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // output to a terminal or a pipe must not fail on EINTR
  ::sigaction(SIGINT, &action, &g_previous_interrupt);
  ::sigaction(SIGTERM, &action, &g_previous_terminate);
  on_iteration = [next = std::move(on_iteration)](const IterationRecord& record) {
    const bool go_on = !next || next(record);
    return go_on && g_received == 0;
  };
}

StopOnSignal::~StopOnSignal() {
  ::sigaction(SIGINT, &g_previous_interrupt, nullptr);
  ::sigaction(SIGTERM, &g_previous_terminate, nullptr);
}

int StopOnSignal::received() { return g_received; }

}  // namespace torq::cli
