#pragma once
// The one gnuplot process of a `spinhold synth` run (ground code, POSIX).
#include <memory>
#include <string>

namespace spinhold::synth {

/// Starts gnuplot at construction, so that its start-up (libraries, fonts) overlaps the
/// synthesis, and hands it the shared plot settings. send() puts gnuplot commands into a
/// temporary file and queues its `load`, which a thread writes into gnuplot's standard input
/// while the caller goes on computing; gnuplot draws each plot as its commands arrive. finish() closes the input and waits for
/// gnuplot to exit. gnuplot's messages go to this process's standard output.
class Plotter {
 public:
  /// `preamble`: the commands every plot shares (terminal, axes, line types).
  explicit Plotter(const std::string& preamble);
  /// Without finish(): closes gnuplot's input (it draws what it has) and waits, never throws.
  ~Plotter();
  Plotter(Plotter&&) noexcept;
  Plotter& operator=(Plotter&&) = delete;
  Plotter(const Plotter&) = delete;
  Plotter& operator=(const Plotter&) = delete;

  void send(const std::string& commands);
  /// Waits for gnuplot and removes the temporary files; throws std::runtime_error naming
  /// `what` (the plots' folder) if gnuplot could not be started, its commands could not be
  /// written, or it exited with an error.
  void finish(const std::string& what);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace spinhold::synth
