#include "sim/synth/plotter.hpp"

#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <pthread.h>
#include <sys/wait.h>

namespace spinhold::synth {

struct Plotter::Impl {
  std::FILE* pipe{nullptr};
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<std::string> queue;
  bool closed{false};
  bool write_failed{false};
  int status{-1};   // pclose's wait status
  std::thread feeder;

  // The feeder writes and closes the pipe with SIGPIPE blocked: if gnuplot dies, the writes
  // fail with EPIPE instead of killing this process (the pending signal goes with the thread).
  void feed() {
    sigset_t pipe_signal;
    sigemptyset(&pipe_signal);
    sigaddset(&pipe_signal, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_signal, nullptr);
    for (;;) {
      std::string chunk;
      {
        std::unique_lock<std::mutex> lock(mutex);
        ready.wait(lock, [this] { return closed || !queue.empty(); });
        if (queue.empty()) {
          break;
        }
        chunk = std::move(queue.front());
        queue.pop_front();
      }
      if (!write_failed &&
          (std::fwrite(chunk.data(), 1, chunk.size(), pipe) != chunk.size() || std::fflush(pipe) != 0)) {
        write_failed = true;
      }
    }
    status = pclose(pipe);
  }

  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      closed = true;
    }
    ready.notify_one();
    if (feeder.joinable()) {
      feeder.join();
    }
  }
};

Plotter::Plotter(const std::string& preamble) : impl_(std::make_unique<Impl>()) {
  std::fflush(stdout);  // gnuplot shares standard output
  impl_->pipe = popen("gnuplot 2>&1", "w");
  if (impl_->pipe != nullptr) {
    impl_->queue.push_back(preamble);
    Impl* impl = impl_.get();
    impl->feeder = std::thread([impl] { impl->feed(); });
  }
}

Plotter::Plotter(Plotter&&) noexcept = default;

Plotter::~Plotter() {
  if (impl_) {
    impl_->close();
  }
}

void Plotter::send(std::string commands) {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->queue.push_back(std::move(commands));
  }
  impl_->ready.notify_one();
}

void Plotter::finish(const std::string& what) {
  impl_->close();
  if (impl_->pipe == nullptr || impl_->write_failed || impl_->status != 0) {
    throw std::runtime_error("gnuplot failed drawing the plots in " + what +
                             (impl_->pipe == nullptr ? " (could not start it)"
                             : impl_->write_failed ? " (it stopped reading its input)"
                                                   : " (exit status " + std::to_string(WEXITSTATUS(impl_->status)) + ")") +
                             "; is gnuplot-nox installed?");
  }
}

}  // namespace spinhold::synth
