# ebug-frame: decode and encode XBee frames and eBug messages for people debugging a radio link.
# Host-only C++20 (exceptions, nlohmann-json, CLI11); the library part is linked by the tests.
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

add_library(ebug_frame_tool STATIC hex.cpp frame_json.cpp message_json.cpp frame_tool.cpp schema_doc.cpp)
target_include_directories(ebug_frame_tool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# ebug_auth_host: signing and verifying with --key-file (auth/ builds on protocol/; host tool only).
target_link_libraries(ebug_frame_tool PUBLIC ebug_protocol ebug_auth_host nlohmann_json::nlohmann_json)
ebug_host_warnings(ebug_frame_tool)

add_executable(ebug-frame ebug_frame_main.cpp)
target_link_libraries(ebug-frame PRIVATE ebug_frame_tool ebug_tools_common)
ebug_host_warnings(ebug-frame)
# `cmake --install BUILD_DIR [--prefix DIR]` copies the tool to <prefix>/bin (docs/user-guide.md).
install(TARGETS ebug-frame)
