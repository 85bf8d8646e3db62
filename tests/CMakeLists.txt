find_package(GTest REQUIRED)
include(GoogleTest)

# One-line registration of a unit test mirroring common/.
function(wildfire_unit_test name)
  add_executable(${name} unit/${name}.cc)
  target_link_libraries(${name} PRIVATE wildfire_core GTest::gtest_main)
  wildfire_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

wildfire_unit_test(spread_test)
wildfire_unit_test(fire_model_test)
wildfire_unit_test(coverage_test)
wildfire_unit_test(controller_test)
wildfire_unit_test(link_model_test)
wildfire_unit_test(team_metrics_test)
wildfire_unit_test(load_scenario_test)
wildfire_unit_test(flags_test)
wildfire_unit_test(dump_json_test)
wildfire_unit_test(world_test)
target_compile_definitions(load_scenario_test PRIVATE
  WILDFIRE_PAPER_YAML="${PROJECT_SOURCE_DIR}/scripts/scenarios/paper.yaml")

add_executable(paper_scenario_test unit/paper_scenario_test.cc)
target_link_libraries(paper_scenario_test PRIVATE wildfire_core GTest::gtest_main)
wildfire_warnings(paper_scenario_test)
gtest_discover_tests(paper_scenario_test PROPERTIES LABELS "unit;slow" DISCOVERY_TIMEOUT 60)

# Multi-process tests: real processes over real Fast DDS, a domain per test.
if(WILDFIRE_WITH_DDS)
  add_executable(hostile_participant integration/hostile_participant.cc)
  target_link_libraries(hostile_participant PRIVATE wildfire_dds)
  wildfire_warnings(hostile_participant)
  foreach(t distributed_equals_inprocess agent_killed agent_rejoin late_joiner late_start hostile_participant secure_team paper_smoke realtime_paper netns_lab swarm_30 swarm_100
            swarm_failures disk_full dds_floor)
    add_test(NAME ${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/${t}.sh)
    set_tests_properties(${t} PROPERTIES LABELS integration TIMEOUT 240 RUN_SERIAL TRUE
      SKIP_RETURN_CODE 77
      ENVIRONMENT "WILDFIRE_BIN=${CMAKE_BINARY_DIR}/bin;WILDFIRE_ROOT=${PROJECT_SOURCE_DIR}")
  endforeach()
  # Faults as a user makes them (kill and restart, freeze), one run per mode.
  foreach(m lockstep realtime secure)
    add_test(NAME faults_${m} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/faults.sh ${m})
    set_tests_properties(faults_${m} PROPERTIES LABELS integration TIMEOUT 240 RUN_SERIAL TRUE
      ENVIRONMENT "WILDFIRE_BIN=${CMAKE_BINARY_DIR}/bin;WILDFIRE_ROOT=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()

add_test(NAME plot_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/unit/plot_run_test.sh)
# RUN_SERIAL: it also runs the main job's plotting through run_swarm.sh (a DDS run).
set_tests_properties(plot_run PROPERTIES LABELS unit TIMEOUT 120 RUN_SERIAL TRUE
  ENVIRONMENT "WILDFIRE_BIN=${CMAKE_BINARY_DIR}/bin;WILDFIRE_ROOT=${PROJECT_SOURCE_DIR}")

# The protocol's own tests, both modes: fake transport, fake time.
foreach(t lockstep_clock_test view_assembler_test lockstep_agent_test lockstep_station_test
    radio_medium_test free_running_test)
  add_executable(${t} unit/protocol/${t}.cc)
  target_include_directories(${t} PRIVATE unit)
  target_link_libraries(${t} PRIVATE wildfire_core GTest::gtest_main)
  wildfire_warnings(${t})
  gtest_discover_tests(${t} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endforeach()

# The Python side (pytest, Debian's python3-pytest): the sweep end to end, and the supervisor
# module every script uses (domains, process groups, shm clean-up, exit codes). No cache and no
# bytecode is written into the tree.
foreach(t sweep supervisor)
  add_test(NAME ${t} COMMAND /usr/bin/python3 -m pytest -p no:cacheprovider -q
    ${CMAKE_CURRENT_SOURCE_DIR}/unit/${t}_test.py)
  set_tests_properties(${t} PROPERTIES LABELS unit TIMEOUT 180
    ENVIRONMENT "WILDFIRE_BIN=${CMAKE_BINARY_DIR}/bin;WILDFIRE_ROOT=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()

# DDS Security: the keystore scripts and the keystore checks (one ctest: the
# keystore it makes, about 3 s, is then made once), and the documents against
# real Fast DDS (a tiny local IDL type).
if(WILDFIRE_WITH_DDS)
  add_executable(security_test unit/security_test.cc)
  target_link_libraries(security_test PRIVATE wildfire_security GTest::gtest_main)
  target_compile_definitions(security_test PRIVATE
    WILDFIRE_MAKE_KEYSTORE="${PROJECT_SOURCE_DIR}/scripts/make_keystore.sh"
    WILDFIRE_MAKE_BAD_IDENTITY="${PROJECT_SOURCE_DIR}/scripts/make_bad_identity.sh")
  wildfire_warnings(security_test)
  add_test(NAME security_test COMMAND security_test)
  set_tests_properties(security_test PROPERTIES LABELS unit TIMEOUT 120)
  # The DDS layer's conversions and content filters, and the .npy writer.
  add_executable(convert_test unit/convert_test.cc)
  target_link_libraries(convert_test PRIVATE wildfire_dds GTest::gtest_main)
  wildfire_warnings(convert_test)
  gtest_discover_tests(convert_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  add_test(NAME make_keystore COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/unit/make_keystore_test.sh)
  set_tests_properties(make_keystore PROPERTIES LABELS unit TIMEOUT 120 ENVIRONMENT "WILDFIRE_ROOT=${PROJECT_SOURCE_DIR}")

  set(secure_gen ${CMAKE_CURRENT_BINARY_DIR}/secure_pair_gen)
  set(secure_idl ${CMAKE_CURRENT_SOURCE_DIR}/integration/secure_pair.idl)
  add_custom_command(
    OUTPUT ${secure_gen}/secure_pair.cxx ${secure_gen}/secure_pairPubSubTypes.cxx
    COMMAND ${CMAKE_COMMAND} -E make_directory ${secure_gen}
    COMMAND ${FASTDDSGEN} -replace -cs -d ${secure_gen} ${secure_idl} > ${secure_gen}/fastddsgen.log
    DEPENDS ${secure_idl}
    COMMENT "fastddsgen secure_pair.idl")
  add_library(secure_pair_msgs STATIC ${secure_gen}/secure_pair.cxx ${secure_gen}/secure_pairPubSubTypes.cxx)
  target_include_directories(secure_pair_msgs SYSTEM PUBLIC ${secure_gen})
  target_link_libraries(secure_pair_msgs PUBLIC fastrtps fastcdr)
  add_executable(secure_pair integration/secure_pair.cc)
  target_link_libraries(secure_pair PRIVATE wildfire_security secure_pair_msgs Threads::Threads)
  wildfire_warnings(secure_pair)
  add_test(NAME secure_pair COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/secure_pair.sh)
  set_tests_properties(secure_pair PROPERTIES LABELS integration TIMEOUT 240 RUN_SERIAL TRUE
    ENVIRONMENT "WILDFIRE_BIN=${CMAKE_BINARY_DIR}/bin;WILDFIRE_ROOT=${PROJECT_SOURCE_DIR}")
endif()
