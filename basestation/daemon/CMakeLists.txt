# The base-station daemon (ebug-basestation): one controller per eBug on the host (offboard, paper §5).
# Without a camera and a radio it runs the embedded SIL arena (arena_sim.h): a SIL camera (true poses, or
# rendered frames through ebug_vision) -> tracking -> controllers -> XBee frames -> firmware on simulated drives.
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSERIAL REQUIRED IMPORTED_TARGET libserial)  # the XBee coordinator's port
# The live view's HTTP server (live_server.h): Debian's cpp-httplib, a compiled library with pkg-config.
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

file(GLOB EBUG_DAEMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The live view's page, compiled in as bytes (web_assets.h), regenerated when a file of web/ changes.
file(GLOB EBUG_WEB_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
set(EBUG_WEB_ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_custom_command(
  OUTPUT ${EBUG_WEB_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${EBUG_WEB_ASSETS_CPP} -DBASE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/web
          "-DFILES=${EBUG_WEB_FILES}" -P ${PROJECT_SOURCE_DIR}/toolchains/cmake/EmbedWebAssets.cmake
  DEPENDS ${EBUG_WEB_FILES} ${PROJECT_SOURCE_DIR}/toolchains/cmake/EmbedWebAssets.cmake
  COMMENT "Embedding the live view's page (basestation/daemon/web/)"
  VERBATIM)
add_library(ebug_daemon STATIC ${EBUG_DAEMON_SOURCES} ${EBUG_WEB_ASSETS_CPP})
target_include_directories(ebug_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ebug_daemon
  PUBLIC ebug_tracking ebug_vision ebug_hil ebug_core
  PRIVATE ebug_frame_tool tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json spdlog::spdlog PkgConfig::LIBSERIAL
          PkgConfig::CPP_HTTPLIB)
ebug_host_warnings(ebug_daemon)

add_executable(ebug-basestation ${CMAKE_CURRENT_SOURCE_DIR}/tools/ebug_basestation_main.cpp
                                ${CMAKE_CURRENT_SOURCE_DIR}/tools/lab_main.cpp
                                ${CMAKE_CURRENT_SOURCE_DIR}/tools/sil_run.cpp
                                ${CMAKE_CURRENT_SOURCE_DIR}/tools/sweep_main.cpp)
target_link_libraries(ebug-basestation PRIVATE ebug_daemon CLI11::CLI11 spdlog::spdlog)
ebug_host_warnings(ebug-basestation)
# `cmake --install BUILD_DIR [--prefix DIR]` copies the tool to <prefix>/bin (docs/user-guide.md).
install(TARGETS ebug-basestation)
# The lab daemon as a systemd service (docs/basestation.md, "systemd"): <prefix>/lib/systemd/system.
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/systemd/ebug-basestation.service DESTINATION lib/systemd/system)

# `ebug-hil world` (the fake lab) runs a scenario, which is a daemon configuration: its run part is linked
# into the ebug-hil executable (a leaf, made in hil/CMakeLists.txt) here, so that the ebug_hil library does
# not depend on basestation/ (docs/architecture.md).
target_sources(ebug-hil PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tools/world_command.cpp)
target_include_directories(ebug-hil PRIVATE ${PROJECT_SOURCE_DIR}/hil/tools)
target_link_libraries(ebug-hil PRIVATE ebug_daemon)
