/* gcc -fsyntax-only check of the whole Handy Board firmware against the Interactive C stubs. */
#include "ic_stubs.h"
#include "protocol.c"
#include "robot_core.c"
#include "motion.c"
#include "align.c"
#include "tick.c"
#include "requests.c"
#include "state_io.c"
#define main firmware_main
#include "handyboard.c"
