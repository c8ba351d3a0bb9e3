#include "sim/synth/plotter.hpp"

#include <atomic>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include <pthread.h>
#include <sys/wait.h>
#include <unistd.h>

namespace spinhold::synth {

struct Plotter::Impl {
  std::FILE* pipe{nullptr};
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<std::string> queue;
  bool closed{false};
  std::atomic<bool> write_failed{false};  // set by both threads
  int status{-1};   // pclose's wait status
  std::vector<std::string> files;   // command files gnuplot loads, removed at the end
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
    for (const std::string& f : files) {
      std::error_code ignored;
      std::filesystem::remove(f, ignored);
    }
    files.clear();
  }

  // gnuplot reads a pipe one byte per read(2) (≈ 0.1 s of system time for the synthesis
  // plots) but a loaded file through stdio: the commands go into a temporary file and the
  // pipe carries only the `load` line. Returns false if the file cannot be written.
  bool queue_file(const std::string& commands) {
    std::string path = (std::filesystem::temp_directory_path() / "spinhold-plot-XXXXXX").string();
    const int fd = mkstemp(path.data());
    if (fd < 0) {
      return false;
    }
    files.push_back(path);
    std::FILE* f = fdopen(fd, "w");
    if (f == nullptr) {
      ::close(fd);
      return false;
    }
    const bool ok = std::fwrite(commands.data(), 1, commands.size(), f) == commands.size();
    if (std::fclose(f) != 0 || !ok) {
      return false;
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      queue.push_back("load '" + path + "'\n");
    }
    ready.notify_one();
    return true;
  }
};

Plotter::Plotter(const std::string& preamble) : impl_(std::make_unique<Impl>()) {
  std::fflush(stdout);  // gnuplot shares standard output
  impl_->pipe = popen("gnuplot 2>&1", "w");
  if (impl_->pipe != nullptr) {
    if (!impl_->queue_file(preamble)) {
      impl_->write_failed = true;
    }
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

void Plotter::send(const std::string& commands) {
  if (impl_->pipe != nullptr && !impl_->queue_file(commands)) {
    impl_->write_failed = true;
  }
}

void Plotter::finish(const std::string& what) {
  impl_->close();
  if (impl_->pipe == nullptr || impl_->write_failed || impl_->status != 0) {
    throw std::runtime_error("gnuplot failed drawing the plots in " + what +
                             (impl_->pipe == nullptr ? " (could not start it)"
                             : impl_->write_failed ? " (its commands could not be passed on)"
                                                   : " (exit status " + std::to_string(WEXITSTATUS(impl_->status)) + ")") +
                             "; is gnuplot-nox installed?");
  }
}

}  // namespace spinhold::synth
