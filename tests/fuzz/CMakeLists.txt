# libFuzzer targets (EBUG_FUZZ, clang): the XBee frame parser, the eBug message decoder and the
# signed-message verify path (auth/), with
# AddressSanitizer and UBSan. The protocol and core sources are compiled into each target with the
# same instrumentation, so coverage reaches into the library. toolchains/run-fuzzers runs them.
set(EBUG_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
get_target_property(EBUG_FUZZ_PROTOCOL_SOURCES ebug_protocol SOURCES)
get_target_property(EBUG_FUZZ_CORE_SOURCES ebug_core SOURCES)
get_target_property(EBUG_FUZZ_AUTH_SOURCES ebug_auth SOURCES)

add_custom_target(ebug_fuzzers)
foreach(name xbee_parser message_decode signed_verify)
  add_executable(fuzz_${name} fuzz_${name}.cpp ${EBUG_FUZZ_PROTOCOL_SOURCES} ${EBUG_FUZZ_CORE_SOURCES}
                              ${EBUG_FUZZ_AUTH_SOURCES})
  target_include_directories(fuzz_${name} PRIVATE
    $<TARGET_PROPERTY:ebug_auth,INTERFACE_INCLUDE_DIRECTORIES>
    $<TARGET_PROPERTY:ebug_protocol,INTERFACE_INCLUDE_DIRECTORIES>
    $<TARGET_PROPERTY:ebug_core,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_options(fuzz_${name} PRIVATE ${EBUG_FUZZ_FLAGS})
  target_link_options(fuzz_${name} PRIVATE ${EBUG_FUZZ_FLAGS})
  ebug_host_warnings(fuzz_${name})
  add_dependencies(ebug_fuzzers fuzz_${name})
endforeach()
