// LeakSanitizer: when ODE reports an internal error inside a step (a corrupted
// model, a blow-up), robot3d's handler throws out of dWorldQuickStep, and the
// 80 bytes of job bookkeeping ODE allocated for that step are never freed.
// The run is over by then; the tests that provoke it suppress exactly that.

extern "C" const char* __lsan_default_suppressions() { return "leak:PreallocateJobInfos\n"; }
