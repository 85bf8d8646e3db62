# The sanitizers' runtime options for this project, sourced by tests/sanitizers/run.sh
# (every test of a sanitized build) and scripts/fuzz.sh. Every report halts the
# process (the build has -fno-sanitize-recover too); known reports inside Fast DDS
# 2.9.1 and the libraries it brings are suppressed in the commented files beside this
# one, each with its upstream issue. With an argument DIR, reports are written to
# DIR/report.<pid> in place of stderr, which is not always kept (a process of a run
# logs into its run directory): run.sh reads DIR to fail the test.
_san_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
_san_log="${1:+:log_path=$1/report}"
# new_delete_type_mismatch=0: Fast DDS 2.9.1 deletes every reader's and writer's statistics
# members (StatisticsReaderAncillary, 64 bytes) through a base without a virtual destructor
# (StatisticsAncillary, src/cpp/statistics/rtps/StatisticsBase.hpp), at every participant
# teardown; fixed upstream by eProsima/Fast-DDS#4448 (2.14), not in Debian's 2.9.1. ASan has no
# suppression by function for this report, and nothing is lost by turning it off here: the
# check needs sized operator delete, which clang 14 does not emit (no -fsized-deallocation), so
# it can only ever fire in the g++-built Fast DDS library, never in this project's code.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1:allocator_may_return_null=0:new_delete_type_mismatch=0${_san_log}"
export LSAN_OPTIONS="suppressions=$_san_dir/lsan.supp:print_suppressions=0${1:+:log_path=$1/report}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$_san_dir/ubsan.supp${1:+:log_path=$1/report}"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:history_size=4:suppressions=$_san_dir/tsan.supp${1:+:log_path=$1/report}"
unset _san_dir _san_log
