# libFuzzer targets (USOLVER_FUZZ, clang): the C3D reader, the recording reader, the wire decoders
# with the live engine's admission, the model loader, the actor file, and the NatNet and QTM RT decoders. scripts/fuzz.sh builds and runs them
# (docs/fuzzing.md); fuzz_seeds writes their seed corpus from what the project ships.
foreach(t c3d recording wire model actor natnet qtm)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_c3d PRIVATE usolver::replay)
target_link_libraries(fuzz_recording PRIVATE usolver::replay)
target_link_libraries(fuzz_wire PRIVATE usolver::engine)
target_link_libraries(fuzz_model PRIVATE usolver::inference)
target_link_libraries(fuzz_actor PRIVATE usolver::fit)
target_link_libraries(fuzz_natnet PRIVATE usolver::capture)
target_link_libraries(fuzz_qtm PRIVATE usolver::capture)
add_executable(fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE usolver::replay usolver::capture)
