# Fuzzing the readers of bad input (DESIGN.md "Errors": bad input is an InputError, never a crash,
# a hang or any other exception). One target per reader, fuzz/<reader>_fuzz.cpp, each defining
# LLVMFuzzerTestOneInput and catching twin::InputError only.
#
# Always (any compiler): <reader>_replay = replay_main.cpp + the target, and a ctest test
# fuzz_replay_<reader> replaying fuzz/corpus/<reader>, so every crash once found stays fixed.
# With clang and -DTWIN_FUZZ=ON: <reader>_fuzz libFuzzer executables (ASan + UBSan), and twin_core
# instrumented for coverage so that libFuzzer is guided through our reader code. Typical run:
#   CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz-clang -G Ninja -DTWIN_FUZZ=ON \
#     -DTWIN_BUILD_BENCHMARKS=OFF -DTWIN_BUILD_TESTS=OFF
#   build-fuzz-clang/fuzz/ply_fuzz -max_total_time=60 -max_len=4096 /tmp/corpus_ply
option(TWIN_FUZZ "Build libFuzzer targets (clang only)" OFF)

set(TWIN_FUZZ_READERS ply pcd ptx xyz urdf cell_yaml program trajectory_csv mesh)

foreach(_reader ${TWIN_FUZZ_READERS})
  add_executable(${_reader}_replay replay_main.cpp ${_reader}_fuzz.cpp)
  target_link_libraries(${_reader}_replay PRIVATE twin_core)
  add_test(NAME fuzz_replay_${_reader}
    COMMAND ${_reader}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_reader})
  set_tests_properties(fuzz_replay_${_reader} PROPERTIES TIMEOUT 300 LABELS fuzz)
endforeach()

if(TWIN_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES Clang)
    set(_sanitizers address,undefined)
    # Coverage for libFuzzer inside the library under test; consumers of twin_core (the CLI, tools,
    # the replays) then need the sanitizer runtimes at link time.
    target_compile_options(twin_core PRIVATE -fsanitize=fuzzer-no-link,${_sanitizers}
      -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
    target_link_options(twin_core INTERFACE -fsanitize=${_sanitizers})
    foreach(_reader ${TWIN_FUZZ_READERS})
      add_executable(${_reader}_fuzz ${_reader}_fuzz.cpp)
      target_compile_options(${_reader}_fuzz PRIVATE -fsanitize=fuzzer,${_sanitizers}
        -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
      target_link_options(${_reader}_fuzz PRIVATE -fsanitize=fuzzer,${_sanitizers})
      target_link_libraries(${_reader}_fuzz PRIVATE twin_core)
    endforeach()
  else()
    message(WARNING "TWIN_FUZZ=ON needs clang (libFuzzer); building only the corpus replays")
  endif()
endif()
