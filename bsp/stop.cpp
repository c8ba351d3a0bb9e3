#include "bsp/stop.hpp"

#include <signal.h>

#include <csignal>

namespace spinhold::bsp {
namespace {

volatile std::sig_atomic_t g_stop = 0;

extern "C" void on_stop_signal(int) { g_stop = 1; }

}  // namespace

bool install_stop_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking wait returns (EINTR) and the loop looks
  return ::sigaction(SIGTERM, &sa, nullptr) == 0 && ::sigaction(SIGINT, &sa, nullptr) == 0;
}

bool stop_requested() { return g_stop != 0; }

}  // namespace spinhold::bsp
