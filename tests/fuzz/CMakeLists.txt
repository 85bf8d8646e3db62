# libFuzzer harnesses of everything that parses input from files and the network
# (scripts/fuzz.sh runs them; README "Fuzzing"). With WILDFIRE_FUZZ (the
# address,undefined build of scripts/build.sh --sanitize) each is a libFuzzer
# binary; in every other build it runs its inputs once (standalone_main.cc).
# Either way ctest runs each harness over its corpus (tests/fuzz/corpus/NAME:
# the seeds, and every crash input kept as a regression case).
set(fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
function(wildfire_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN})
  wildfire_warnings(${name})
  if(WILDFIRE_FUZZ)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    # Given files, libFuzzer runs each once and exits (no fuzzing, nothing written).
    add_test(NAME ${name}_corpus COMMAND ${WILDFIRE_TEST_LAUNCHER} sh -c "exec \"$0\" \"$1\"/*"
             $<TARGET_FILE:${name}> ${fuzz_corpus}/${name})
  else()
    target_sources(${name} PRIVATE standalone_main.cc)
    add_test(NAME ${name}_corpus COMMAND ${name} ${fuzz_corpus}/${name})
  endif()
  set_tests_properties(${name}_corpus PROPERTIES LABELS "unit;cpp;fuzz" TIMEOUT ${t120})
  set_property(GLOBAL APPEND PROPERTY WILDFIRE_CPP_TESTS ${name})
endfunction()

wildfire_fuzzer(scenario_fuzz wildfire_core)
wildfire_fuzzer(npy_fuzz wildfire_core)
wildfire_fuzzer(delay_packet_fuzz wildfire_netlab)
wildfire_fuzzer(channel_packet_fuzz wildfire_core)
if(WILDFIRE_WITH_DDS)
  wildfire_fuzzer(dds_samples_fuzz wildfire_dds)
  wildfire_fuzzer(view_assembler_fuzz wildfire_dds)
  wildfire_fuzzer(live_query_fuzz wildfire_live)
  target_link_libraries(live_query_fuzz PRIVATE PkgConfig::HTTPLIB)
  # The binary seeds (tests/fuzz/corpus/*/seed_*), written once by hand: make_seeds DIR.
  add_executable(make_seeds make_seeds.cc)
  target_link_libraries(make_seeds PRIVATE wildfire_dds)
  wildfire_warnings(make_seeds)
endif()
