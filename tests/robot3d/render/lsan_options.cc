// Under -fsanitize=address, LeakSanitizer asks the program for default options: point it at
// the committed suppression file (Mesa's OSMesa keeps a few framebuffer objects it never
// frees, see lsan.supp). LSAN_OPTIONS in the environment still adds to or overrides this.
// Without sanitizers the function is never called.

extern "C" const char* __lsan_default_options() {
  return "suppressions=" ROBOT3D_LSAN_SUPPRESSIONS;
}
