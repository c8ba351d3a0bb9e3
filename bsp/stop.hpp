#pragma once
// Stop requests from the operating system: SIGTERM and SIGINT set a flag that the flight
// binary's loops poll once per cycle, so that it ends after a whole cycle (and can write what
// it has to) instead of being killed in the middle of one. Requirement BSP-05.
namespace spinhold::bsp {

/// Installs the handler for SIGTERM and SIGINT. False if the system refused (errno kept).
bool install_stop_handler();
/// True once SIGTERM or SIGINT arrived after install_stop_handler().
bool stop_requested();

}  // namespace spinhold::bsp
