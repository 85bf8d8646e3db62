# Sanitized builds (scripts/build.sh --sanitize LIST, into a folder of their own):
#   WILDFIRE_SANITIZE   a comma list of address, undefined, thread (empty: none)
#   WILDFIRE_FUZZ       also build the libFuzzer harnesses of tests/fuzz (clang only)
# A sanitizer is a property of the whole build (every object, the generated IDL
# code included, must be instrumented alike), so these are the only flags this
# project sets for every target. Every report halts the process
# (-fno-sanitize-recover); tests/sanitizers/ has the runtime options and the
# suppressions of reports inside Fast DDS 2.9.1.
set(WILDFIRE_SANITIZE "" CACHE STRING "Sanitizers: a comma list of address, undefined, thread")
option(WILDFIRE_FUZZ "Build the libFuzzer harnesses (tests/fuzz; needs clang)" OFF)

if(WILDFIRE_SANITIZE)
  string(REPLACE "," ";" wildfire_sanitizers "${WILDFIRE_SANITIZE}")
  foreach(s IN LISTS wildfire_sanitizers)
    if(NOT s MATCHES "^(address|undefined|thread)$")
      message(FATAL_ERROR "WILDFIRE_SANITIZE = ${WILDFIRE_SANITIZE}: '${s}' is not one of address, undefined, thread")
    endif()
  endforeach()
  if("thread" IN_LIST wildfire_sanitizers AND "address" IN_LIST wildfire_sanitizers)
    message(FATAL_ERROR "WILDFIRE_SANITIZE = ${WILDFIRE_SANITIZE}: thread and address cannot be combined")
  endif()
  string(REPLACE ";" "," wildfire_sanitize_flag "${wildfire_sanitizers}")
  # -O1 with frame pointers: stacks a reader can follow, at about 2x the Release time.
  add_compile_options(-fsanitize=${wildfire_sanitize_flag} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g -O1)
  add_link_options(-fsanitize=${wildfire_sanitize_flag})
  # Every test runs under tests/sanitizers/run.sh: the options, and a failure for any report
  # of any process the test started. Executables (the unit tests) through CMake's emulator
  # hook, the scripts through WILDFIRE_TEST_LAUNCHER (tests/CMakeLists.txt).
  set(WILDFIRE_TEST_LAUNCHER ${PROJECT_SOURCE_DIR}/tests/sanitizers/run.sh)
  # The programs are about 2x slower under ASan, 5-10x under TSan: every test's timeout scales.
  if("thread" IN_LIST wildfire_sanitizers)
    set(WILDFIRE_TIMEOUT_SCALE 5)
    # The clock call TSan cannot see, over one it can (tests/sanitizers/tsan_clock_shim.cc),
    # in every program: linked into each target made after this, and pulled from the archive
    # ahead of the C library's.
    add_library(wildfire_tsan_shim STATIC ${PROJECT_SOURCE_DIR}/tests/sanitizers/tsan_clock_shim.cc)
    link_libraries(wildfire_tsan_shim)
    add_link_options(-Wl,--undefined=pthread_mutex_clocklock)
  else()
    set(WILDFIRE_TIMEOUT_SCALE 3)
  endif()
  set(CMAKE_CROSSCOMPILING_EMULATOR ${WILDFIRE_TEST_LAUNCHER})
  # What the scripts read to know the programs are sanitized (run_swarm.sh sets no
  # address-space cap: the sanitizers reserve terabytes of it).
  file(WRITE ${CMAKE_BINARY_DIR}/bin/sanitizers "${wildfire_sanitize_flag}\n")
else()
  set(WILDFIRE_TEST_LAUNCHER "")
  set(WILDFIRE_TIMEOUT_SCALE 1)
  file(REMOVE ${CMAKE_BINARY_DIR}/bin/sanitizers)
endif()

if(WILDFIRE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WILDFIRE_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14")
  endif()
  # Coverage for libFuzzer's guidance in every object; the harnesses link the fuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The tests' timeouts, t60 ... t480 (seconds, scaled in a sanitized build).
foreach(base 60 120 180 240 480)
  math(EXPR t${base} "${base} * ${WILDFIRE_TIMEOUT_SCALE}")
endforeach()
