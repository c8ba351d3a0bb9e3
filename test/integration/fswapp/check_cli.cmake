# spinhold-fsw command line: bad arguments and bad configurations exit 2 with a message that
# says what and where, as does an unusable CAN interface; --version prints the version (requirement TSK-40, docs/fsw.md).
#   cmake -DFSW=<spinhold-fsw> -DROOT=<repo> -DWORK=<dir> -P check_cli.cmake
cmake_minimum_required(VERSION 3.25)
file(MAKE_DIRECTORY "${WORK}")
file(READ "${ROOT}/sim/fsw-config/reference.cfg" ref)

set(failures "")
function(expect name code pattern)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  TIMEOUT 20)
  if(NOT rc STREQUAL "${code}")
    set(failures "${failures}${name}: exit ${rc}, expected ${code}\n${err}\n" PARENT_SCOPE)
  elseif(NOT err MATCHES "${pattern}")
    set(failures "${failures}${name}: stderr does not match '${pattern}':\n${err}\n" PARENT_SCOPE)
  endif()
endfunction()

function(config name text)
  file(WRITE "${WORK}/${name}.cfg" "${text}")
endfunction()

string(REPLACE "drill.radius_m = 1.5" "drill.radius_m = 1.5m" bad_number "${ref}")
config(bad_number "${bad_number}")
config(unknown "${ref}estimator.capture_gian = 0.1\n")
string(REPLACE "drill.bottom_z_m = -22.0" "" missing "${ref}")
config(missing "${missing}")
# Box 1 moved onto box 0: overlapping boxes, refused by the mass model.
string(REPLACE "body.box.1.min_m =  0.0  0.0 -20.0" "body.box.1.min_m = -1.0  0.0 -20.0" overlap "${ref}")
config(overlap "${overlap}")
string(REPLACE "sample_time_s = 0.1" "sample_time_s = 0.2" period "${ref}")
config(period "${period}")

set(cfg --config "${ROOT}/sim/fsw-config/reference.cfg")
expect(no_args 2 "--can IFACE is required" ${FSW})
expect(no_config 2 "--config FILE is required" ${FSW} --can vcan0)
expect(unknown_arg 2 "unknown or incomplete argument '--speed'" ${FSW} --can vcan0 ${cfg} --speed 2)
expect(bad_priority 2 "--rt-priority: expected an integer" ${FSW} --can vcan0 ${cfg} --rt-priority 120)
expect(bad_timing_log 2 "--timing-log: cannot create .*no-such-dir/t.txt" ${FSW} --can vcan0 ${cfg} --timing-log "${WORK}/no-such-dir/t.txt")
expect(no_file 2 "cannot open .*nonexistent.cfg" ${FSW} --can vcan0 --config "${WORK}/nonexistent.cfg")
expect(bad_number 2 "bad_number.cfg:[0-9]+: drill.radius_m: not a finite decimal number" ${FSW} --can vcan0 --config "${WORK}/bad_number.cfg")
expect(unknown_key 2 "unknown.cfg:[0-9]+: estimator.capture_gian: unknown key" ${FSW} --can vcan0 --config "${WORK}/unknown.cfg")
expect(missing_key 2 "drill.bottom_z_m: required key missing" ${FSW} --can vcan0 --config "${WORK}/missing.cfg")
expect(overlap 2 "on-board prior rejected: boxes overlap \\(body.box.0 and body.box.1\\)" ${FSW} --can vcan0 --config "${WORK}/overlap.cfg")
expect(period 2 "sample_time_s differs from the controller design" ${FSW} --can vcan0 --config "${WORK}/period.cfg")
# --checkpoint (CKP-21): a path that cannot hold the record is exit 2 with what, where and why;
# a stored record the task rejects is reported and the start goes on (here to the CAN error).
expect(checkpoint_no_dir 2 "--checkpoint: checkpoint .*no-such-dir/f.ckp: its directory cannot be used: No such file" ${FSW} --can vcan0 ${cfg} --checkpoint "${WORK}/no-such-dir/f.ckp")
expect(checkpoint_is_dir 2 "--checkpoint: checkpoint .*: exists and is not a regular file" ${FSW} --can vcan0 ${cfg} --checkpoint "${WORK}")
expect(checkpoint_period 2 "--checkpoint-period-s: expected seconds in \\[1, 3600\\]" ${FSW} --can vcan0 ${cfg} --checkpoint "${WORK}/f.ckp" --checkpoint-period-s 0.5)
expect(checkpoint_period_alone 2 "--checkpoint-period-s needs --checkpoint FILE" ${FSW} --can vcan0 ${cfg} --checkpoint-period-s 20)
file(WRITE "${WORK}/garbage.ckp" "not a checkpoint")
expect(checkpoint_rejected 2 "garbage.ckp: rejected: wrong length.*--can nosuchcan9: " ${FSW} --can nosuchcan9 ${cfg} --checkpoint "${WORK}/garbage.ckp")
# --opt=value as well as --opt value (getopt_long).
expect(bad_priority_eq 2 "--rt-priority: expected an integer" ${FSW} --can=vcan0 --config=${ROOT}/sim/fsw-config/reference.cfg --rt-priority=120)
expect(no_file_eq 2 "cannot open .*nonexistent.cfg" ${FSW} --can=vcan0 --config=${WORK}/nonexistent.cfg)
expect(missing_value 2 "unknown or incomplete argument '--config'" ${FSW} --can vcan0 --config)
expect(stray 2 "unexpected argument 'extra'" ${FSW} --can vcan0 ${cfg} extra)
# A CAN interface that does not exist (or a kernel without CAN): exit 2 as for `spinhold sim`,
# never a hang.
expect(no_can 2 "--can nosuchcan9: " ${FSW} --can nosuchcan9 ${cfg})
expect(no_can_eq 2 "--can nosuchcan9: " ${FSW} --can=nosuchcan9 ${cfg})
# --version: the CMake project version on stdout, exit 0.
execute_process(COMMAND ${FSW} --version RESULT_VARIABLE rc OUTPUT_VARIABLE out TIMEOUT 20)
if(NOT rc STREQUAL "0" OR NOT out MATCHES "^spinhold-fsw ${VERSION}\n$")
  set(failures "${failures}version: exit ${rc}, stdout '${out}', expected 'spinhold-fsw ${VERSION}'\n")
endif()

if(failures)
  message(FATAL_ERROR "spinhold-fsw command line:\n${failures}")
endif()
message(STATUS "spinhold-fsw command line: all cases as expected")
