# libFuzzer targets (scripts/fuzz.sh): clang only, configured with -DQUADLAB_FUZZ=ON and
# -DQUADLAB_SANITIZE=address,undefined (the build-asan/ of scripts/test.sh --sanitize address,undefined).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "QUADLAB_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++-14")
endif()
if(NOT QUADLAB_SANITIZE MATCHES "address")
  message(FATAL_ERROR "QUADLAB_FUZZ needs -DQUADLAB_SANITIZE=address,undefined")
endif()

# Coverage feedback from the code under test, not only from the harness. The other executables
# linking these layers get the sanitizer runtime's no-op coverage hooks.
target_compile_options(quadlab_codec PRIVATE -fsanitize=fuzzer-no-link)
target_compile_options(quadlab_http PRIVATE -fsanitize=fuzzer-no-link)

# The JSON parser and the spec codec live in the codec layer, the head scanner in the HTTP one.
set(fuzz_json_parse_layer quadlab_codec)
set(fuzz_spec_layer quadlab_codec)
set(fuzz_scan_head_layer quadlab_http)
foreach(name json_parse spec scan_head)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${fuzz_${name}_layer})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()

# Each target once over its seed corpus: a quick regression check inside ctest.
foreach(name json_parse spec scan_head)
  add_test(NAME fuzz_${name}.corpus
           COMMAND fuzz_${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
endforeach()
