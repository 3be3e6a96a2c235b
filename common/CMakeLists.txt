# The formation-control core: portable C++14, no heap, no exceptions, no STL.
# Every source in src/ belongs to the core (globbed so that parallel work never edits one list).
file(GLOB EBUG_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
ebug_portable_library(ebug_core
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES ${EBUG_CORE_SOURCES}
  # AVR: compact code (toolchains/cmake/EbugPortable.cmake) but for what motion_step runs every step,
  # which keeps its own prologues: motion_step's cycle budget (tests/avr/core.cmake) is nearly spent.
  # escape.cpp is compact although motion_step calls it every step: it saves 328 B of flash for about
  # 55 cycles of the step in the taper (motion bench segment 4) and 85 of the escaping step (segment 8).
  # velocity_controller.cpp and wall_following.cpp too: they pay for vc_catch_up's stopping cap
  # (local_motion.cpp, ~110 B); with it and the catch-up on, the step in the taper (motion bench
  # segment 4) takes 61 cycles more, 30,911. formation_error.cpp too, once the feed-forward's
  # in_the_way_to_fp test and the catch-up's cap were both in: 142 B for about 80 cycles of the formation
  # bench's follower step (31,767 of its 32,000 at most). angular_controller.cpp, avoidance.cpp and
  # fast_log.cpp too, once vc_catch_up's cap was held (velocity_controller.cpp, ~280 B; they save 170 B):
  # with both, core proof 24,458 -> 24,566 B, the step in the taper (motion bench segment 4) 28,363 ->
  # 28,609 cycles, avoidance among 32 objects (segment 3) 35,970 -> 36,818 of 64,000, the formation
  # bench's follower step 31,767 -> 31,816 of 32,000.
  AVR_COMPACT AVR_FAST
    src/angle.cpp
    src/local_motion.cpp)
