# Cross toolchain for the eBug: avr-gcc (Debian gcc-avr 5.4) for the ATxmega128A1 at 32 MHz.
# Used by the `ebug` preset. The MCU and clock are cache settings so a board with another part can
# override them (-DEBUG_AVR_MCU=..., -DEBUG_F_CPU=...); every AVR target gets them through
# ebug_avr_target() in toolchains/cmake/EbugAvr.cmake, which also lets the simavr cycle-count images
# be built for an atmega1284p in the same tree.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR avr)

find_program(AVR_GCC avr-gcc REQUIRED)
find_program(AVR_GXX avr-g++ REQUIRED)
find_program(AVR_OBJCOPY avr-objcopy REQUIRED)
find_program(AVR_SIZE avr-size REQUIRED)
find_program(AVR_NM avr-nm REQUIRED)
find_program(AVR_OBJDUMP avr-objdump REQUIRED)

set(CMAKE_C_COMPILER ${AVR_GCC})
set(CMAKE_CXX_COMPILER ${AVR_GXX})
set(CMAKE_ASM_COMPILER ${AVR_GCC})
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(EBUG_AVR ON CACHE BOOL "Building for the AVR target" FORCE)
set(EBUG_AVR_MCU "atxmega128a1" CACHE STRING "avr-gcc -mmcu of the eBug")
set(EBUG_F_CPU "32000000" CACHE STRING "CPU clock in Hz (F_CPU)")

set(_ebug_avr_common "-Os -ffunction-sections -fdata-sections -fshort-enums -Wall -Wextra")
set(CMAKE_C_FLAGS_INIT "${_ebug_avr_common}")
set(CMAKE_CXX_FLAGS_INIT
    "${_ebug_avr_common} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
# Linker relaxation turns calls and jumps within reach into their short forms: about 2.5 % less
# flash and a few cycles less per call (docs/performance.md).
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,--gc-sections -mrelax")

# Nothing from the host may leak into the cross build.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
