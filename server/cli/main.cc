// The srblab executable: everything is in cli.cc so that tests can drive the same code.
#include "srblab/cli/cli.h"

// Mesa's OSMesa keeps a few hundred bytes per GL context until exit; in ASan builds LeakSanitizer
// would turn every clean exit of a process that rendered a plot into a failure. Only LSan calls
// this hook (see tests/render/lsan_suppressions_test.cc for the measured leak).
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

int main(int argc, char** argv) { return srblab::server::Main(argc, argv); }
