# HIL-12 (docs/sdd/hil.md): can this build's programs, as they run here (natively, or under the
# cross build's qemu-user), use a CAN_RAW socket with every option bsp/socketcan.cpp sets?
# Label hil-target: run in the HIL VM (toolchain/test.sh, one boot with the hil label); the
# qemu-system guest tests at the end boot their own VMs (label vm-pair, run on the host).
add_executable(spinhold_probe_can_raw probe_can_raw.cpp)
spinhold_warnings(spinhold_probe_can_raw)
add_test(NAME hil_target_can_raw_probe COMMAND spinhold_probe_can_raw)
if(CMAKE_CROSSCOMPILING)
  # Debian 12's qemu-user (QEMU 7.2) translates no SOL_CAN_RAW option and neither SO_RXQ_OVFL
  # nor SO_TIMESTAMPNS: it answers ENOPROTOOPT itself, without asking the kernel (docs/hil.md).
  # The test asserts exactly that refusal, so it fails, pointing here, the day the emulator
  # serves the socket and the flight binary can close the loop over vcan0 under it.
  set_tests_properties(hil_target_can_raw_probe PROPERTIES LABELS hil-target SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "rx: setsockopt\\(SOL_CAN_RAW, CAN_RAW_FD_FRAMES\\): FAILED \\(ENOPROTOOPT")
else()
  set_tests_properties(hil_target_can_raw_probe PROPERTIES LABELS hil-target SKIP_RETURN_CODE 77)
endif()
# The flight binary itself under the emulator on vcan0: the board support refuses the socket
# with a clear error naming the call and the interface, and spinhold-fsw exits 1 (no hang, no
# crash). Same future as the probe: it fails here once qemu-user serves CAN_RAW.
if(CMAKE_CROSSCOMPILING AND TARGET spinhold-fsw)
  add_test(NAME hil_target_fsw_on_vcan0 COMMAND spinhold-fsw --can vcan0
           --config ${PROJECT_SOURCE_DIR}/sim/fsw-config/reference.cfg --lockstep)
  # Outside the VM (no vcan0) it skips; in it the probe's test fails if vcan0 is missing.
  set_tests_properties(hil_target_fsw_on_vcan0 PROPERTIES LABELS hil-target TIMEOUT 60
    SKIP_REGULAR_EXPRESSION "no such interface on CAN interface|Address family not supported"
    PASS_REGULAR_EXPRESSION "setsockopt\\(CAN_RAW_FD_FRAMES\\) on CAN interface 'vcan0': Protocol not available")
endif()
# HIL-13: the CAN <-> byte-stream link that joins the simulator's VM and a target's VM.
add_executable(spinhold_can_link can_link.cpp)
target_link_libraries(spinhold_can_link PRIVATE spinhold_bsp spinhold_fsw_can)
spinhold_warnings(spinhold_can_link)

# HIL-13: this cross build's programs in a qemu-system-aarch64 guest (Debian's arm64 kernel;
# armhf programs run there as AArch32), on the guest's own vcan0: the probe, then spinhold-fsw
# closing the loop against the host build's spinhold sim in the x86-64 HIL VM. These tests boot
# their VMs themselves, so they run on the host (label vm-pair; toolchain/test.sh), not inside
# the HIL VM (which runs -L hil-target -LE vm-pair).
if(CMAKE_CROSSCOMPILING AND TARGET spinhold-fsw AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm)")
  set(SPINHOLD_HOST_BUILD_DIR ${PROJECT_SOURCE_DIR}/build/host-release CACHE PATH
      "host-release build whose spinhold sim and spinhold_can_link the hil-target VM tests use")
  # One boot of each VM per target: the probe, lockstep and (aarch64, the lander computer's:
  # another 60 s) real time.
  set(_modes lockstep)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^aarch64")
    set(_modes lockstep,realtime)
  endif()
  add_test(NAME hil_target_guest_closed_loop
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_target.sh ${_modes} aarch64
                   ${SPINHOLD_HOST_BUILD_DIR} $<TARGET_FILE:spinhold-fsw> $<TARGET_FILE:spinhold_can_link>
                   $<TARGET_FILE:spinhold_probe_can_raw> ${PROJECT_SOURCE_DIR}/sim/scenarios/reference.toml
                   ${PROJECT_SOURCE_DIR}/sim/fsw-config/reference.cfg ${CMAKE_CURRENT_BINARY_DIR}/guest 30)
  set_tests_properties(hil_target_guest_closed_loop PROPERTIES
    LABELS "hil-target;vm-pair" RUN_SERIAL TRUE TIMEOUT 900)
endif()
# Its command line and its refusal of a missing interface (no CAN needed: label unit).
add_test(NAME hil_can_link_usage COMMAND spinhold_can_link vcan0)
set_tests_properties(hil_can_link_usage PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "^usage: can_link IFACE DEVICE \\[READY_FILE\\]")
add_test(NAME hil_can_link_no_interface COMMAND spinhold_can_link nosuch0 /dev/null)
set_tests_properties(hil_can_link_no_interface PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "can_link: FAILED: .*CAN interface 'nosuch0'")
