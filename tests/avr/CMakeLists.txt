# AVR image checks (ebug preset): the core proof image, symbol audit, size budgets and simavr
# cycle counts. Budgets come from the core issue; docs/performance.md reports the measured figures.
include(${CMAKE_CURRENT_SOURCE_DIR}/core.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/canary.cmake)
