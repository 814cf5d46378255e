// LeakSanitizer suppressions for this suite (used only in -DSRBLAB_SANITIZE=ON builds).
//
// These tests render plots, and Mesa keeps per-context allocations of each OSMesa context
// (one per HTTP or job thread) until exit; that is Mesa's, not ours (the same suppression as
// tests/render/lsan_suppressions_test.cc). LSan asks for this hook at exit, so no LSAN_OPTIONS
// or suppression file is needed; without the sanitizer the function is simply unused.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
