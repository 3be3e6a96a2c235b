# `cmake --install` puts the systemd unit where systemd reads it and the daemon where the unit starts
# it (docs/basestation.md, "systemd"). Run as
#   cmake -DBUILD_DIR=... -DOUT=... -P install_check.cmake
# after a build of every installed tool; installs into OUT (removed first) with OUT as the prefix.
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${OUT}"
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "cmake --install ${BUILD_DIR} failed (${status}): ${err}")
endif()
set(unit "${OUT}/lib/systemd/system/ebug-basestation.service")
if(NOT EXISTS "${unit}")
  message(FATAL_ERROR "no systemd unit at ${unit}:\n${out}")
endif()
file(READ "${unit}" text)
# The unit names the default prefix's daemon: /usr/local/bin/ebug-basestation is <prefix>/bin here.
string(REGEX MATCH "\nExecStart=/usr/local/(bin/ebug-basestation) [^\n]*--config /etc/ebug/lab.toml" exec "${text}")
if(NOT exec)
  message(FATAL_ERROR "${unit}: no ExecStart=/usr/local/bin/ebug-basestation --config /etc/ebug/lab.toml")
endif()
if(NOT EXISTS "${OUT}/${CMAKE_MATCH_1}")
  message(FATAL_ERROR "the unit starts ${CMAKE_MATCH_1}, which cmake --install did not put in ${OUT}")
endif()
foreach(line "KillSignal=SIGTERM" "Restart=on-failure" "WantedBy=multi-user.target")
  string(FIND "${text}" "\n${line}\n" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${unit}: no ${line}")
  endif()
endforeach()
file(REMOVE_RECURSE "${OUT}")
