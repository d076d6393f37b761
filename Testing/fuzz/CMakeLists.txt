# libFuzzer targets (clang only: -DDEPVR_BUILD_FUZZERS=ON with CMAKE_CXX_COMPILER=clang++).
# `make fuzz` builds them with ASan + UBSan and runs each for FUZZ_SECONDS on its corpus.
foreach(target Options TransferFunction Scene ReadVolume)
  add_executable(depvrFuzz${target} depvrFuzz${target}.cxx)
  target_link_libraries(depvrFuzz${target} PRIVATE depvrApp)
  target_link_options(depvrFuzz${target} PRIVATE -fsanitize=fuzzer)
endforeach()
