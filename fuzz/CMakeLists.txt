# libFuzzer targets for the input readers (issue: robustness). Built only with
# clang and -DHIBMPM_FUZZ=ON (scripts/fuzz.sh does both); the whole library is
# then instrumented with -fsanitize=fuzzer-no-link,address,undefined.
foreach(target stl obj plot3d case_file)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE hibmpm)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
