// Linked into every program of the ThreadSanitizer build only (cmake/sanitizers.cmake).
//
// TSan (clang 14) has no interceptor for pthread_mutex_clocklock (llvm/llvm-project#62623,
// google/sanitizers#1620), which libstdc++ 12 calls for std::timed_mutex::try_lock_until on
// steady_clock. Fast DDS 2.9.1 does, at every send (RTPSParticipantImpl::sendSync's
// send-resources mutex: eProsima/Fast-DDS#3222), so TSan never sees that lock and reports
// its unlock ("unlock of an unlocked mutex"), and would report every access it orders. Rather
// than suppress what follows, the call is defined here, ahead of the C library's, over the one
// TSan does intercept (pthread_mutex_timedlock), the deadline moved from the caller's clock to
// CLOCK_REALTIME. (pthread_cond_clockwait, the same for condition variables, TSan intercepts.)
#include <pthread.h>
#include <time.h>

namespace {

timespec OnRealtime(clockid_t clock, const timespec* abstime) {
  timespec now_c{}, now_r{};
  clock_gettime(clock, &now_c);
  clock_gettime(CLOCK_REALTIME, &now_r);
  long long ns =
      (abstime->tv_sec - now_c.tv_sec) * 1000000000LL + (abstime->tv_nsec - now_c.tv_nsec);
  if (ns < 0) ns = 0;
  ns += now_r.tv_nsec;
  timespec out{};
  out.tv_sec = now_r.tv_sec + ns / 1000000000LL;
  out.tv_nsec = ns % 1000000000LL;
  return out;
}

}  // namespace

extern "C" int pthread_mutex_clocklock(pthread_mutex_t* m, clockid_t clock,
                                       const struct timespec* abstime) {
  const timespec t = OnRealtime(clock, abstime);
  return pthread_mutex_timedlock(m, &t);
}
