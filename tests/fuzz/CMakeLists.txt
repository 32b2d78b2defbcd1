# Replays of the fuzz corpus (fuzz/corpus/, seeds and regression inputs) on
# every CI run, without clang: each libFuzzer target (fuzz/*_fuzzer.cpp)
# linked with a plain main (fuzz/replay_main.cpp) that feeds it every file.
# Fuzzing itself: tools/fuzz.sh (clang-14, libFuzzer).
foreach(target scene mesh)
  add_executable(tessera_fuzz_replay_${target}
    ${PROJECT_SOURCE_DIR}/fuzz/${target}_fuzzer.cpp ${PROJECT_SOURCE_DIR}/fuzz/replay_main.cpp)
  target_link_libraries(tessera_fuzz_replay_${target} PRIVATE tessera_scenes tessera_warnings)
  add_test(NAME fuzz_replay_${target}
           COMMAND tessera_fuzz_replay_${target} ${PROJECT_SOURCE_DIR}/fuzz/corpus/${target})
endforeach()
