# libFuzzer targets (make fuzz): built by Clang with REMORA_FUZZ=ON, which instruments the whole
# build for coverage and AddressSanitizer/UBSan.
add_executable(scene_fuzzer scene_fuzzer.cpp)
target_link_libraries(scene_fuzzer PRIVATE remora_solver)
add_executable(campaign_spec_fuzzer campaign_spec_fuzzer.cpp)
target_link_libraries(campaign_spec_fuzzer PRIVATE remora_campaign)
# Two levels below the repository root, like study/campaigns/.
target_compile_definitions(campaign_spec_fuzzer PRIVATE
  REMORA_FUZZ_WORK_DIR="${CMAKE_SOURCE_DIR}/build-fuzz/campaign-input")
add_executable(ic_file_fuzzer ic_file_fuzzer.cpp ic_file_description.cpp ic_file_values.cpp)
target_link_libraries(ic_file_fuzzer PRIVATE remora_solver)
add_executable(result_ingest_fuzzer result_ingest_fuzzer.cpp)
target_link_libraries(result_ingest_fuzzer PRIVATE remora_campaign)
foreach(target scene_fuzzer campaign_spec_fuzzer ic_file_fuzzer result_ingest_fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
